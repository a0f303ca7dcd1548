// ReplaySource: a log replayed on the caller's clock, with rebased times, speed, loop and gap counting.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "app/sources/replay_source.hpp"

using namespace riftlab;
using namespace riftlab::app;

namespace {

tracker::log::ImuLog makeLog(int n, double t0, double period, int gap_at = -1) {
    tracker::log::ImuLog log;
    double t = t0;
    for (int i = 0; i < n; ++i) {
        tracker::log::LogRecord r;
        r.sample.t_s = t;
        r.sample.gyro_imu.x() = i;
        log.records.push_back(r);
        t += (i == gap_at) ? 5 * period : period;  // a gap of 4 missing samples after gap_at
    }
    return log;
}

// A riftlab CSV text of n samples at 1 kHz with mag; line `bad_at` (0-based sample) gets `field` = `value`.
std::string checkedLogText(int n, const std::string& mag_unit, std::mt19937& rng, int bad_at = -1, int field = 0,
                           const std::string& value = "") {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::string text =
        "# mag_unit=" + mag_unit + "\nt_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z,mag_x,mag_y,mag_z,mag_valid\n";
    for (int i = 0; i < n; ++i) {
        std::vector<std::string> f = {std::to_string(1.0 + i * 1e-3)};
        for (int k = 0; k < 6; ++k) f.push_back(std::to_string(u(rng) * (k < 3 ? 3.0 : 12.0)));
        for (int k = 0; k < 3; ++k) f.push_back(std::to_string(u(rng) * 0.5));
        f.push_back(i % 7 == 3 ? "0" : "1");
        if (i == bad_at) f[static_cast<std::size_t>(field)] = value;
        for (std::size_t k = 0; k < f.size(); ++k) text += (k ? "," : "") + f[k];
        text += "\n";
    }
    return text;
}

// checkLogSamples over the records and over the columns of the same text: both pass, or both fail with one error.
std::string checkBoth(const std::string& text, const std::string& name) {
    auto records = tracker::log::readImuLogFromMemory(text, name);
    auto columns = tracker::log::readImuLogColumnsFromMemory(text, name);
    REQUIRE(records.ok());
    REQUIRE(columns.ok());
    const Expected<void> a = checkLogSamples(*records, name);
    const Expected<void> b = checkLogSamples(*columns, name);
    REQUIRE(a.ok() == b.ok());
    if (a.ok()) return "";
    CHECK(a.error().code == b.error().code);
    CHECK(a.error().message == b.error().message);
    return b.error().message;
}

}  // namespace

TEST_CASE("the column checks give the record checks' first error on bad logs", "[replay][checks]") {
    std::mt19937 rng(20);
    CHECK(checkBoth(checkedLogText(50, "gauss", rng), "good.csv").empty());
    struct Bad {
        int at, field;
        std::string value, fragment;
    };
    const std::vector<Bad> bad = {
        {49, 0, "2e10", "sample 50 (t = 2e+10 s): time 2e+10 s"},
        {4, 2, "-1500", "sample 5 (t = 1.004 s): gyro 1500 rad/s"},
        {9, 6, "3000", "sample 10 (t = 1.009 s): accel 3000 m/s^2"},
        {12, 8, "2e5", "sample 13 (t = 1.012 s): magnetometer 200000 gauss"},
        {3, 8, "2e5", ""},  // mag_valid = 0 there: its magnetometer is not checked
        {49, 0, "4000", "sample 50 (t = 4000 s): time gap 3998.95 s"},
    };
    for (const Bad& b : bad) {
        const std::string message = checkBoth(checkedLogText(50, "gauss", rng, b.at, b.field, b.value), "bad.csv");
        INFO(message);
        if (b.fragment.empty()) {
            CHECK(message.empty());
        } else {
            CHECK(message.rfind("bad.csv: ", 0) == 0);
            CHECK(message.find(b.fragment) != std::string::npos);
        }
    }
    CHECK(checkBoth(checkedLogText(20, "uT", rng, 5, 7, "1e6"), "ut.csv").find("magnetometer 1e+06 uT") !=
          std::string::npos);
    // Random logs with one or two bad values anywhere (the first error wins): the same outcome in both forms.
    std::uniform_int_distribution<int> at(0, 39), field(0, 9), pick(0, 4);
    const char* values[] = {"1e300", "-2e3", "1e11", "5e5", "0.5"};
    int failed = 0;
    for (int k = 0; k < 300; ++k) {
        std::string text = checkedLogText(40, k % 2 ? "uT" : "gauss", rng, at(rng), field(rng), values[pick(rng)]);
        if (!tracker::log::readImuLogFromMemory(text, "r.csv").ok()) continue;  // time going back: the reader's error
        failed += checkBoth(text, "r.csv").empty() ? 0 : 1;
    }
    CHECK(failed > 50);  // most mutations are implausible values, so the comparison saw errors
}

TEST_CASE("readCheckedLogColumns: the errors of readCheckedLog", "[replay][checks]") {
    const auto dir = std::filesystem::temp_directory_path() / "riftlab_checked_columns_test";
    std::filesystem::create_directories(dir);
    std::mt19937 rng(21);
    const auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream((dir / name).string(), std::ios::binary) << text;
        return (dir / name).string();
    };
    const std::vector<std::string> paths = {
        write("good.csv", checkedLogText(30, "gauss", rng)),
        write("gyro.csv", checkedLogText(30, "gauss", rng, 7, 1, "1e4")),
        write("back.csv", checkedLogText(30, "gauss", rng, 7, 0, "0.5")),
        write("empty.csv", ""),
        (dir / "missing.csv").string(),
        dir.string(),
    };
    for (const std::string& p : paths) {
        INFO(p);
        const auto a = readCheckedLog(p);
        const auto b = readCheckedLogColumns(p);
        REQUIRE(a.ok() == b.ok());
        if (a.ok()) {
            REQUIRE(b->size() == a->records.size());
            for (std::size_t i = 0; i < b->size(); ++i) CHECK(b->sample(i).gyro_imu == a->records[i].sample.gyro_imu);
        } else {
            CHECK(a.error().code == b.error().code);
            CHECK(a.error().message == b.error().message);
        }
    }
    CHECK(readCheckedLogColumns(paths[0]).ok());
    CHECK(readCheckedLogColumns(paths[1]).error().message.find("gyro 10000 rad/s") != std::string::npos);
    CHECK(readCheckedLogColumns(paths[4]).error().code == ErrorCode::kNotFound);
    std::filesystem::remove_all(dir);
}

TEST_CASE("replay delivers samples up to now on a rebased clock", "[replay]") {
    auto src = ReplaySource::fromLog(makeLog(100, 50.0, 0.01));
    REQUIRE(src.ok());
    std::vector<tracker::ImuSample> out;
    (*src)->read(0.0, out);
    REQUIRE(out.size() == 1);
    CHECK(out[0].t_s == Approx(0.0));
    (*src)->read(0.105, out);
    CHECK(out.size() == 11);
    CHECK(out.back().t_s == Approx(0.10));
    CHECK_FALSE((*src)->finished());
    (*src)->read(100.0, out);
    CHECK(out.size() == 100);
    CHECK((*src)->finished());
    CHECK((*src)->stats().samples == 100);
    CHECK((*src)->stats().lost_samples == 0);
    CHECK_FALSE((*src)->live());
    CHECK_THAT((*src)->description(), Catch::Contains("100 samples") && Catch::Contains("100 Hz"));
}

TEST_CASE("replay speed, loop and gaps", "[replay]") {
    ReplayOptions o;
    o.speed = 2.0;
    o.loop = true;
    auto src = ReplaySource::fromLog(makeLog(10, 0.0, 0.1, 4), o);
    REQUIRE(src.ok());
    std::vector<tracker::ImuSample> out;
    (*src)->read(0.48, out);  // 0.96 s of log at speed 2: samples 0..4 (t = 0..0.4) and 5 at t = 0.9
    CHECK(out.size() == 5 + 1);
    CHECK((*src)->stats().lost_samples == 4);
    (*src)->read(10.0, out);
    CHECK_FALSE((*src)->finished());  // looped
    for (std::size_t i = 1; i < out.size(); ++i) CHECK(out[i].t_s > out[i - 1].t_s);
}

TEST_CASE("replay refuses bad options, empty logs and missing files", "[replay]") {
    ReplayOptions bad;
    bad.speed = 0.0;
    CHECK_FALSE(ReplaySource::fromLog(makeLog(3, 0, 0.01), bad).ok());
    CHECK_FALSE(ReplaySource::fromLog(tracker::log::ImuLog{}).ok());
    auto missing = ReplaySource::open("/nonexistent/x.csv");
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().code == ErrorCode::kNotFound);
}
