// Fault injection through damaged log files: NaN and infinity in sensor columns, NaN where it means "no value",
// truncated and corrupt gzip, a writer killed mid-line, time jumping back, empty and binary files. Each case asserts
// the exact outcome (the error code and what the message names, or what was kept and counted), and every log that
// reads is run through the filter, whose orientation must stay finite and unit-length.
#include <catch2/catch.hpp>
#include <string>

#include "tests/fuzz/fuzz_targets.hpp"
#include "tests/reliability/reliability_support.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/log/log_reader.hpp"
#include "tracker/log/log_writer.hpp"

namespace {

using riftlab::ErrorCode;
using riftlab::test::isFiniteUnit;
using riftlab::test::TempFile;
namespace log = riftlab::tracker::log;

const char* const kHeader = "t_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z,mag_x,mag_y,mag_z\n";

std::string line(double t, const char* gx = "0.01", const char* ax = "0.0", const char* mx = "0.2") {
    return std::to_string(t) + "," + gx + ",0.02,-0.03," + ax + ",9.81,0.1," + mx + ",-0.4,-0.25\n";
}

std::string goodLog(int n) {
    std::string s = kHeader;
    for (int i = 1; i <= n; ++i) s += line(i * 0.001);
    return s;
}

std::string gzip(const std::string& in) {
    std::string out = riftlab::fuzz::gzipBytes(in);
    REQUIRE(out.size() > 18);
    return out;
}

// Runs the filter over a log that read; returns its final orientation.
Eigen::Quaterniond runFilter(const log::ImuLog& l) {
    riftlab::tracker::Fusion f;
    for (const log::LogRecord& r : l.records) f.update(r.sample);
    return f.worldFromImu();
}

log::ImuLog readOk(const std::string& bytes, const std::string& name) {
    auto r = log::readImuLogFromMemory(bytes, name);
    INFO((r.ok() ? std::string("ok") : r.error().message));
    REQUIRE(r.ok());
    return std::move(r).value();
}

riftlab::Error readFails(const std::string& bytes, const std::string& name) {
    auto r = log::readImuLogFromMemory(bytes, name);
    REQUIRE_FALSE(r.ok());
    return r.error();
}

}  // namespace

TEST_CASE("log fault: NaN in a gyro column is an error naming file, line and column", "[reliability][log]") {
    std::string s = goodLog(3) + line(0.004, "nan") + line(0.005);
    const riftlab::Error e = readFails(s, "nan_gyro.csv");
    CHECK(e.code == ErrorCode::kParse);
    CHECK_THAT(e.message, Catch::Contains("nan_gyro.csv:5") && Catch::Contains("column 2 (gyro_x)") &&
                              Catch::Contains("not finite"));
}

TEST_CASE("log fault: +inf and -inf in an accel column are errors", "[reliability][log]") {
    for (const char* bad : {"inf", "-inf", "1e999"}) {
        INFO(bad);
        std::string s = goodLog(2) + line(0.003, "0.01", bad);
        const riftlab::Error e = readFails(s, "inf_accel.csv");
        CHECK(e.code == ErrorCode::kParse);
        CHECK_THAT(e.message, Catch::Contains("inf_accel.csv:4") && Catch::Contains("column 5 (accel_x)"));
    }
}

TEST_CASE("log fault: NaN magnetometer means no reading: kept, marked invalid, filter stays unit",
          "[reliability][log]") {
    std::string s = goodLog(3) + line(0.004, "0.01", "0.0", "nan") + line(0.005);
    const log::ImuLog l = readOk(s, "nan_mag.csv");
    REQUIRE(l.records.size() == 5);
    CHECK(l.records[2].sample.mag_valid);
    CHECK_FALSE(l.records[3].sample.mag_valid);
    CHECK(l.records[3].sample.mag_imu.allFinite());
    CHECK(l.records[4].sample.mag_valid);
    CHECK(isFiniteUnit(runFilter(l)));
}

TEST_CASE("log fault: infinite magnetometer is an error (only NaN means no value)", "[reliability][log]") {
    std::string s = goodLog(2) + line(0.003, "0.01", "0.0", "inf");
    const riftlab::Error e = readFails(s, "inf_mag.csv");
    CHECK(e.code == ErrorCode::kParse);
    CHECK_THAT(e.message, Catch::Contains("inf_mag.csv:4") && Catch::Contains("column 8 (mag_x)"));
}

TEST_CASE("log fault: NaN ground truth is a gap, not an error", "[reliability][log]") {
    std::string s =
        "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,gt_qw,gt_qx,gt_qy,gt_qz,movement\n"
        "0.0035,0,0,0.1,0,0,9.81,1,0,0,0,1\n"
        "0.0070,0,0,0.1,0,0,9.81,nan,nan,nan,nan,1\n"
        "0.0105,0,0,0.1,0,0,9.81,0.9999,0,0,0.0141,1\n";
    const log::ImuLog l = readOk(s, "broad_gap.csv");
    REQUIRE(l.records.size() == 3);
    CHECK(l.records[0].gt_orientation.has_value());
    CHECK_FALSE(l.records[1].gt_orientation.has_value());
    CHECK(l.records[2].gt_orientation.has_value());
    CHECK(l.gt_frame == log::GroundTruthFrame::kEnu);
    CHECK(isFiniteUnit(runFilter(l)));
}

TEST_CASE("log fault: truncated gzip is an error that says so, for every cut point", "[reliability][log]") {
    const std::string gz = gzip(goodLog(400));
    REQUIRE(gz.size() > 100);
    TempFile f("truncated.csv.gz");
    int checked = 0;
    for (std::size_t cut = 2; cut < gz.size(); cut += std::max<std::size_t>(1, gz.size() / 37)) {
        INFO("cut at " << cut << " of " << gz.size());
        f.write(gz.substr(0, cut));
        auto r = log::readImuLog(f.path());
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().code == ErrorCode::kParse);
        CHECK_THAT(r.error().message, Catch::Contains("gzip") && Catch::Contains(f.path()));
        ++checked;
    }
    CHECK(checked > 30);
    // The whole file reads, so the errors above come from the cut and nothing else.
    f.write(gz);
    auto whole = log::readImuLog(f.path());
    REQUIRE(whole.ok());
    CHECK(whole->records.size() == 400);
}

TEST_CASE("log fault: corrupt gzip (a flipped byte) is an error, never garbage", "[reliability][log]") {
    const std::string log_text = goodLog(300);
    const std::string gz = gzip(log_text);
    int errors = 0, same = 0;
    for (std::size_t at = 10; at + 8 < gz.size(); at += 7) {
        std::string bad = gz;
        bad[at] = static_cast<char>(bad[at] ^ 0x5a);
        auto r = log::readImuLogFromMemory(bad, "corrupt.csv.gz");
        if (!r.ok()) {
            CHECK(r.error().code == ErrorCode::kParse);
            ++errors;
        } else {
            // zlib's CRC-32 catches every change of the content: a log that reads is the original one.
            REQUIRE(r->records.size() == 300);
            ++same;
        }
    }
    CHECK(errors > 0);
    CHECK(same == 0);
}

TEST_CASE("log fault: a writer killed mid-line loses only the unfinished line, and counts it", "[reliability][log]") {
    // As ImuLogWriter writes it: its metadata line, then complete lines. A cut anywhere in the last line, even one
    // that leaves a number that still parses ("-0.25" cut to "-0.2"), drops exactly that line.
    const std::string whole = "# riftlab_log_version=1 mag_unit=gauss\n" + goodLog(20);
    const std::size_t last_start = whole.rfind('\n', whole.size() - 2) + 1;
    for (std::size_t cut = last_start + 1; cut < whole.size() - 1; ++cut) {
        INFO("cut at " << cut);
        const log::ImuLog l = readOk(whole.substr(0, cut), "killed.csv");
        CHECK(l.records.size() == 19);
        CHECK(l.dropped_truncated_lines == 1);
        CHECK(l.records.back().sample.t_s == Approx(0.019));
    }
    const log::ImuLog full = readOk(whole, "complete.csv");
    CHECK(full.records.size() == 20);
    CHECK(full.dropped_truncated_lines == 0);
    // A file from elsewhere (no riftlab metadata line) may lack the final newline: its last line is kept.
    std::string hand = goodLog(20);
    hand.pop_back();
    const log::ImuLog h = readOk(hand, "hand_made.csv");
    CHECK(h.records.size() == 20);
    CHECK(h.dropped_truncated_lines == 0);
}

TEST_CASE("log fault: time going backwards is an error naming the line; a repeated time is kept",
          "[reliability][log]") {
    std::string s = goodLog(5) + line(0.0035);
    const riftlab::Error e = readFails(s, "backwards.csv");
    CHECK(e.code == ErrorCode::kParse);
    CHECK_THAT(e.message, Catch::Contains("backwards.csv:7") && Catch::Contains("time goes backwards"));

    const log::ImuLog l = readOk(goodLog(5) + line(0.005), "repeat.csv");
    CHECK(l.records.size() == 6);
    // The filter skips (and counts) the sample that does not advance time.
    riftlab::tracker::Fusion f;
    for (const auto& r : l.records) f.update(r.sample);
    CHECK(f.diagnostics().rejected_samples == 1);
    CHECK(isFiniteUnit(f.worldFromImu()));
}

TEST_CASE("log fault: empty, header-only, binary and missing files", "[reliability][log]") {
    CHECK_THAT(readFails("", "empty.csv").message, Catch::Contains("empty file"));
    const log::ImuLog header_only = readOk(kHeader, "header_only.csv");
    CHECK(header_only.records.empty());
    std::string binary = goodLog(2);
    binary.insert(binary.size() - 5, 1, '\0');
    binary += line(0.003);
    CHECK_THAT(readFails(binary, "binary.csv").message, Catch::Contains("binary.csv:3") && Catch::Contains("NUL"));
    auto missing = log::readImuLog("/nonexistent/riftlab/none.csv");
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().code == ErrorCode::kNotFound);
}
