// riftlab_log: reader and streaming writer of the riftlab CSV / BROAD formats, including every error kind.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/tracker/log/gzip_for_tests.hpp"
#include "tracker/log/log_cut.hpp"
#include "tracker/log/log_reader.hpp"
#include "tracker/log/log_writer.hpp"

using namespace riftlab;
using namespace riftlab::tracker;
using namespace riftlab::tracker::log;

namespace {

using riftlab::tests::gzip;

std::string tempPath(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("riftlab_log_test_" + name)).string();
}

const std::string kBroadText =
    "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,gt_qw,gt_qx,gt_qy,gt_qz,movement\n"
    "0.000000,0.1,0.2,0.3,-0.2,-0.3,9.9,0.2,15.8,-38.3,1,0,0,0,0\n"
    "0.003500,0.1,0.2,0.3,-0.2,-0.3,9.9,0.2,15.8,-38.3,nan,nan,nan,nan,1\n"
    "0.007000,0.1,0.2,0.3,-0.2,-0.3,9.9,0.2,15.8,-38.3,0,1,0,0,1\n";

std::string errorOf(const std::string& text, const std::string& name = "x.csv") {
    auto r = readImuLogFromMemory(text, name);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::kParse);
    return r.error().message;
}

}  // namespace

TEST_CASE("BROAD text is read with its column names, units and NaN gaps", "[log]") {
    auto r = readImuLogFromMemory(kBroadText, "/some/dir/01_trial.csv.gz");
    REQUIRE(r.ok());
    const ImuLog& log = r.value();
    CHECK(log.name == "01_trial");
    CHECK(log.mag_unit == "uT");
    CHECK(log.gt_frame == GroundTruthFrame::kEnu);
    REQUIRE(log.records.size() == 3);
    CHECK(log.records[1].sample.t_s == Approx(0.0035));
    CHECK(log.records[0].sample.gyro_imu.z() == Approx(0.3));
    CHECK(log.records[0].sample.accel_imu.z() == Approx(9.9));
    CHECK(log.records[0].sample.mag_imu.y() == Approx(15.8));
    CHECK(log.records[0].sample.mag_valid);
    CHECK(std::isnan(log.records[0].sample.temperature_c));
    CHECK_FALSE(log.records[0].movement);
    CHECK(log.records[1].movement);
    CHECK(log.records[0].gt_orientation.has_value());
    CHECK_FALSE(log.records[1].gt_orientation.has_value());  // NaN = gap
    REQUIRE(log.records[2].gt_orientation.has_value());
    CHECK(std::abs(log.records[2].gt_orientation->x()) == Approx(1.0));
}

TEST_CASE("gzip is detected from the magic bytes, not the file name", "[log]") {
    auto r = readImuLogFromMemory(gzip(kBroadText), "plain_name.csv");
    REQUIRE(r.ok());
    CHECK(r->records.size() == 3);
    CHECK(r->mag_unit == "uT");
}

TEST_CASE("truncated and corrupt gzip give errors naming the file", "[log]") {
    const std::string gz = gzip(kBroadText);
    for (std::size_t cut : {gz.size() - 1, gz.size() / 2, std::size_t{12}}) {
        const std::string msg = errorOf(gz.substr(0, cut), "cut.csv.gz");
        CHECK_THAT(msg, Catch::Contains("cut.csv.gz") && Catch::Contains("truncated gzip"));
    }
    std::string bad = gz;
    bad[12] = static_cast<char>(bad[12] ^ 0x5a);
    bad[13] = static_cast<char>(bad[13] ^ 0x33);
    auto r = readImuLogFromMemory(bad, "bad.gz");
    if (!r.ok()) CHECK_THAT(r.error().message, Catch::Contains("bad.gz"));  // corrupt data or a bad checksum
}

TEST_CASE("reader errors name file, line and column", "[log]") {
    const std::string h = "t_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n";
    SECTION("empty file") { CHECK_THAT(errorOf("", "e.csv"), Catch::Contains("e.csv") && Catch::Contains("empty")); }
    SECTION("only comments") { CHECK_THAT(errorOf("# mag_unit=gauss\n\n"), Catch::Contains("empty")); }
    SECTION("missing column") {
        CHECK_THAT(errorOf("t_s,gyro_x,gyro_y,accel_x,accel_y,accel_z\n0,0,0,0,0,0\n"),
                   Catch::Contains("x.csv:1") && Catch::Contains("missing column 'gyro_z'"));
    }
    SECTION("non-numeric value") {
        CHECK_THAT(errorOf(h + "0,0,0,0,0,0,9.8\n0.001,0,abc,0,0,0,9.8\n"),
                   Catch::Contains("x.csv:3") && Catch::Contains("column 3 (gyro_y)") && Catch::Contains("'abc'"));
    }
    SECTION("empty field") { CHECK_THAT(errorOf(h + "0,0,,0,0,0,9.8\n"), Catch::Contains("column 3")); }
    SECTION("NaN in a sensor column") {
        CHECK_THAT(errorOf(h + "0,0,0,0,0,nan,9.8\n"),
                   Catch::Contains("x.csv:2") && Catch::Contains("accel_y") && Catch::Contains("not finite"));
    }
    SECTION("inf in a sensor column") { CHECK_THAT(errorOf(h + "0,inf,0,0,0,0,9.8\n"), Catch::Contains("gyro_x")); }
    SECTION("time going backwards") {
        CHECK_THAT(errorOf(h + "0.002,0,0,0,0,0,9.8\n0.001,0,0,0,0,0,9.8\n"),
                   Catch::Contains("x.csv:3") && Catch::Contains("column 1 (t_s)") && Catch::Contains("backwards"));
    }
    SECTION("wrong field count") {
        CHECK_THAT(errorOf(h + "0,0,0,0,0,9.8\n0.1,0,0,0,0,0,9.8\n"),
                   Catch::Contains("x.csv:2") && Catch::Contains("expected 7"));
    }
    SECTION("duplicate column") { CHECK_THAT(errorOf("t_s,t_s,gyro_x\n"), Catch::Contains("duplicates")); }
    SECTION("bad gt_frame") { CHECK_THAT(errorOf("# gt_frame=mars\n" + h), Catch::Contains("x.csv:1")); }
    SECTION("non-unit ground truth") {
        CHECK_THAT(errorOf("t_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z,gt_qw,gt_qx,gt_qy,gt_qz\n"
                           "0,0,0,0,0,0,9.8,0,0,0,0\n"),
                   Catch::Contains("unit quaternion"));
    }
    SECTION("NUL bytes") { CHECK_THAT(errorOf(h + std::string("0,0,0\0,0,0,0,9.8\n", 18)), Catch::Contains("NUL")); }
}

TEST_CASE("a missing file is kNotFound", "[log]") {
    auto r = readImuLog("/nonexistent/riftlab/none.csv");
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::kNotFound);
    CHECK_THAT(r.error().message, Catch::Contains("/nonexistent/riftlab/none.csv"));
}

TEST_CASE("extra columns are ignored, metadata and optional columns are applied", "[log]") {
    const std::string text =
        "# mag_unit=uT gt_frame=enu note=hello\n"
        "comment_col,t_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z,temperature_c,mag_x,mag_y,mag_z,mag_valid\n"
        "hello,0.5,1,2,3,4,5,6,21.5,0.1,0.2,0.3,1\n"
        "world,0.6,1,2,3,4,5,6,nan,nan,nan,nan,1\n"
        "again,0.7,1,2,3,4,5,6,22,0.1,0.2,0.3,0\n";
    auto r = readImuLogFromMemory(text, "m.csv");
    REQUIRE(r.ok());
    CHECK(r->mag_unit == "uT");
    CHECK(r->gt_frame == GroundTruthFrame::kEnu);
    REQUIRE(r->records.size() == 3);
    CHECK(r->records[0].sample.temperature_c == Approx(21.5));
    CHECK(r->records[0].sample.mag_valid);
    CHECK(r->records[0].sample.mag_imu.z() == Approx(0.3));
    CHECK_FALSE(r->records[1].sample.mag_valid);  // NaN mag = no reading
    CHECK(std::isnan(r->records[1].sample.temperature_c));
    CHECK_FALSE(r->records[2].sample.mag_valid);  // mag_valid = 0
    CHECK(r->records[0].sample.accel_imu == Eigen::Vector3d(4, 5, 6));
}

TEST_CASE("a file without mag columns has mag_valid false, no ground truth", "[log]") {
    auto r = readImuLogFromMemory("t_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\r\n0,0,0,0,0,0,9.8\r\n", "n.csv");
    REQUIRE(r.ok());
    REQUIRE(r->records.size() == 1);
    CHECK_FALSE(r->records[0].sample.mag_valid);
    CHECK(r->gt_frame == GroundTruthFrame::kNone);
    CHECK(r->mag_unit == "gauss");
}

TEST_CASE("writer round-trips every field exactly", "[log]") {
    ImuLog log;
    log.mag_unit = "gauss";
    log.gt_frame = GroundTruthFrame::kWorld;
    for (int i = 0; i < 50; ++i) {
        LogRecord r;
        r.sample.t_s = i * 1e-3 + 1.0 / 3.0;
        r.sample.gyro_imu = Eigen::Vector3d(0.1 * i, -std::sqrt(2.0), 1e-9 * i);
        r.sample.accel_imu = Eigen::Vector3d(0.01, 9.80665, -1.0 / 7.0);
        r.sample.mag_imu = Eigen::Vector3d(0.2, -0.3, 0.45 + i);
        r.sample.mag_valid = i % 3 != 0;
        if (!r.sample.mag_valid) r.sample.mag_imu.setZero();
        r.sample.temperature_c = i % 5 == 0 ? std::nan("") : 25.0 + i * 0.01;
        r.sample.host_t_s = i % 2 ? 100.0 + i : std::nan("");
        if (i % 4) r.gt_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitY()));
        if (i % 7) r.gt_position_m = Eigen::Vector3d(0.1, 1.7 + i, -0.2);
        r.movement = i % 2 == 0;
        log.records.push_back(r);
    }
    const std::string path = tempPath("roundtrip.csv");
    REQUIRE(writeImuLog(path, log).ok());
    auto back = readImuLog(path);
    REQUIRE(back.ok());
    CHECK(back->mag_unit == "gauss");
    CHECK(back->gt_frame == GroundTruthFrame::kWorld);
    REQUIRE(back->records.size() == log.records.size());
    for (std::size_t i = 0; i < log.records.size(); ++i) {
        const LogRecord& a = log.records[i];
        const LogRecord& b = back->records[i];
        CHECK(a.sample.t_s == b.sample.t_s);
        CHECK(a.sample.gyro_imu == b.sample.gyro_imu);
        CHECK(a.sample.accel_imu == b.sample.accel_imu);
        CHECK(a.sample.mag_valid == b.sample.mag_valid);
        CHECK(a.sample.mag_imu == b.sample.mag_imu);
        CHECK(std::isnan(a.sample.temperature_c) == std::isnan(b.sample.temperature_c));
        if (!std::isnan(a.sample.temperature_c)) CHECK(a.sample.temperature_c == b.sample.temperature_c);
        CHECK(std::isnan(a.sample.host_t_s) == std::isnan(b.sample.host_t_s));
        CHECK(a.gt_orientation.has_value() == b.gt_orientation.has_value());
        if (a.gt_orientation) CHECK(a.gt_orientation->coeffs() == b.gt_orientation->coeffs());
        CHECK(a.gt_position_m.has_value() == b.gt_position_m.has_value());
        if (a.gt_position_m) CHECK(*a.gt_position_m == *b.gt_position_m);
        CHECK(a.movement == b.movement);
    }
    std::filesystem::remove(path);
}

TEST_CASE("streaming writer: readable after each append, truncated last line dropped", "[log]") {
    const std::string path = tempPath("stream.csv");
    ImuLogWriter w;
    REQUIRE(w.open(path, "uT", GroundTruthFrame::kNone).ok());
    CHECK_FALSE(w.open(path).ok());  // already open
    for (int i = 0; i < 10; ++i) {
        LogRecord r;
        r.sample.t_s = i * 0.001;
        r.sample.accel_imu = Eigen::Vector3d(0, 9.8, 0);
        REQUIRE(w.append(r).ok());
        // Without close(): everything appended so far is on disk (flushed per line).
        auto now = readImuLog(path);
        REQUIRE(now.ok());
        CHECK(now->records.size() == static_cast<std::size_t>(i + 1));
    }
    CHECK(w.recordsWritten() == 10);
    REQUIRE(w.close().ok());
    CHECK_FALSE(w.append(LogRecord{}).ok());

    // Simulate a kill mid-line: cut the file inside the last line.
    std::string content;
    {
        std::ifstream in(path, std::ios::binary);
        content.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::size_t last_start = content.rfind('\n', content.size() - 2) + 1;
    for (std::size_t cut = last_start + 1; cut < content.size() - 1; cut += 7) {
        auto r = readImuLogFromMemory(content.substr(0, cut), "killed.csv");
        REQUIRE(r.ok());
        // Either the partial line parsed as a full line (cut in its last field, kept), or it was dropped and counted.
        CHECK(r->records.size() + static_cast<std::size_t>(r->dropped_truncated_lines) == 10);
    }
    auto cut = readImuLogFromMemory(content.substr(0, last_start + 5), "killed.csv");
    REQUIRE(cut.ok());
    CHECK(cut->records.size() == 9);
    CHECK(cut->dropped_truncated_lines == 1);
    std::filesystem::remove(path);
}

TEST_CASE("the writer reports an unwritable path", "[log]") {
    ImuLogWriter w;
    auto r = w.open("/nonexistent/dir/x.csv");
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::kIo);
    CHECK_THAT(r.error().message, Catch::Contains("/nonexistent/dir/x.csv"));
}

TEST_CASE("garbage never crashes the reader", "[log]") {
    std::uint32_t x = 12345;
    auto rnd = [&] {
        x = x * 1664525u + 1013904223u;
        return x >> 8;
    };
    const std::string alphabet = "0123456789.,-+eEnaif \n\r#=t_sgyrocelxz\x1f\x8b";
    int ok = 0;
    for (int k = 0; k < 300; ++k) {
        std::string s = k % 2 ? kBroadText : std::string();
        const int n = static_cast<int>(rnd() % 200);
        for (int i = 0; i < n; ++i) {
            const std::size_t at = s.empty() ? 0 : rnd() % s.size();
            s.insert(s.begin() + static_cast<long>(at), alphabet[rnd() % alphabet.size()]);
        }
        auto r = readImuLogFromMemory(k % 3 == 0 ? gzip(s).substr(0, rnd() % (s.size() + 20)) : s, "fuzz");
        if (r.ok()) {
            ++ok;
        } else {
            CHECK_THAT(r.error().message, Catch::StartsWith("fuzz"));  // every error names the input
        }
    }
    INFO("inputs that parsed: " << ok);
    SUCCEED("no crash on 300 mutated inputs");
}

TEST_CASE("a log cut to start before its first movement: the right first sample, time re-zeroed", "[log]") {
    // BROAD text at 100 Hz from t = 10 s: still (movement 0) for 2 s, then moving; gyro_x numbers the sample.
    std::string text = "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,gt_qw,gt_qx,gt_qy,gt_qz,movement\n";
    for (int i = 0; i < 400; ++i) {
        char line[160];
        std::snprintf(line, sizeof line, "%.2f,%d,0,0,0,0,9.8,20,0,-40,1,0,0,0,%d\n", 10.0 + 0.01 * i, i,
                      i >= 200 ? 1 : 0);
        text += line;
    }
    auto read = [&text] {
        auto r = readImuLogColumnsFromMemory(text, "cut.csv");
        REQUIRE(r.ok());
        return std::move(*r);
    };
    ImuLogColumns log = read();
    const auto first = startBeforeFirstMovement(log, 0.5);  // first movement at 12.00 s: keep from 11.50 s
    REQUIRE(first.ok());
    CHECK(*first == 150);
    REQUIRE(log.size() == 250);
    CHECK(log.gyro.front().x() == 150.0);
    CHECK(log.t_s.front() == 0.0);
    CHECK(log.t_s[50] == Approx(0.5).margin(1e-9));  // the first movement sample, 0.5 s after the start
    CHECK(log.movementAt(49) == false);
    CHECK(log.movementAt(50) == true);
    CHECK(log.t_s.back() == Approx(2.49).margin(1e-9));
    CHECK(log.gt_q.size() == 250);
    CHECK(log.mag.size() == 250);
    CHECK(log.mag_valid.size() == 250);
    CHECK(log.record(0).sample.t_s == 0.0);
    // The cut starts at the last sample at or before t_m - lead (at least the lead is kept).
    for (const auto& [lead, want] : {std::pair{0.505, 149}, std::pair{0.495, 150}, std::pair{0.01, 199}}) {
        ImuLogColumns l = read();
        INFO("lead " << lead);
        CHECK(*startBeforeFirstMovement(l, lead) == static_cast<std::size_t>(want));
        CHECK(l.gyro.front().x() == want);
        CHECK(l.t_s.front() == 0.0);
    }
    // A lead of 0 starts at the first movement sample; one longer than the rest keeps it all.
    ImuLogColumns at_move = read();
    CHECK(*startBeforeFirstMovement(at_move, 0.0) == 200);
    CHECK(at_move.gyro.front().x() == 200.0);
    ImuLogColumns whole = read();
    CHECK(*startBeforeFirstMovement(whole, 5.0) == 0);
    CHECK(whole.size() == 400);
    CHECK(whole.t_s.front() == 0.0);
    CHECK(whole.t_s[1] == Approx(0.01).margin(1e-9));
    // No movement column, no movement sample, a bad lead: errors, the log unchanged.
    auto no_column =
        readImuLogColumnsFromMemory("t_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n5,0,0,0,0,0,9.8\n", "n.csv");
    REQUIRE(no_column.ok());
    const auto e = startBeforeFirstMovement(*no_column, 0.5);
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().code == ErrorCode::kInvalidArgument);
    CHECK_THAT(e.error().message, Catch::Contains("no movement column"));
    CHECK(no_column->t_s.front() == 5.0);
    ImuLogColumns still = read();
    std::fill(still.movement.begin(), still.movement.end(), std::uint8_t{0});
    CHECK_THAT(startBeforeFirstMovement(still, 0.5).error().message, Catch::Contains("no movement sample"));
    CHECK(still.size() == 400);
    ImuLogColumns bad = read();
    CHECK_FALSE(startBeforeFirstMovement(bad, -1.0).ok());
    CHECK_FALSE(startBeforeFirstMovement(bad, std::nan("")).ok());
    CHECK(bad.size() == 400);
}
