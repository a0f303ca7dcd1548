// `riftlab sim --trajectory` through the binary (issue 29, point 1): a rotation at constant rate about a tilted
// axis, sampled at 59 Hz with jittered time stamps, comes back from `--ideal` as the closed-form gyro,
// accelerometer (gravity + the neck model's centripetal acceleration) and truth; each kind of bad trace is refused
// with exit 2 and its line.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/app/run_command.hpp"
#include "tracker/frames.hpp"
#include "tracker/log/log_reader.hpp"
#include "tracker/math.hpp"
#include "tracker/sim/random.hpp"

namespace fs = std::filesystem;
using namespace riftlab::tracker;

namespace {

const Eigen::Vector3d kOmegaHead = Eigen::Vector3d(-0.5, 1.0, 0.3).normalized() * 3.0;  // rad/s, head frame
const Eigen::Quaterniond kQ0 = quatFromRotationVector(Eigen::Vector3d(0.3, 0.8, -0.2));

Eigen::Quaterniond closedForm(double t) { return kQ0 * quatFromRotationVector(kOmegaHead * t); }

fs::path dir() {
    static const fs::path d = [] {
        fs::path p = fs::temp_directory_path() / ("riftlab_sim_trajectory_" + std::to_string(::getpid()));
        fs::create_directories(p);
        return p;
    }();
    return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string simCommand(const std::string& args) { return std::string(RIFTLAB_APP_EXE) + " sim " + args; }

}  // namespace

TEST_CASE("sim --trajectory --ideal: constant rate about a tilted axis at 59 Hz with jitter gives the closed form",
          "[sim][trajectory]") {
    sim::Rng rng(3);
    std::string csv = "t_s,qw,qx,qy,qz\n";
    char line[160];
    for (int i = 0; i <= 5 * 59; ++i) {
        double t = i == 0 ? 0.0 : i / 59.0 + rng.uniform(-0.004, 0.004);
        t = std::round(t * 1e6) * 1e-6;  // as written (%.6f), so the quaternion is the closed form's at it
        const Eigen::Quaterniond q = closedForm(t);
        std::snprintf(line, sizeof line, "%.6f,%.10f,%.10f,%.10f,%.10f\n", t, q.w(), q.x(), q.y(), q.z());
        csv += line;
    }
    write(dir() / "const_rate.csv", csv);
    const auto r = riftlab::test::runShell(simCommand("--trajectory " + (dir() / "const_rate.csv").string() +
                                                      " --ideal --seed 2 --out " + (dir() / "out.csv").string()));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.find("trajectory") != std::string::npos);
    auto log = log::readImuLog((dir() / "out.csv").string());
    REQUIRE(log.ok());
    REQUIRE(log->records.size() >= 4990);       // the trace's length, about 5 s at 1 kHz
    const Eigen::Vector3d n(0.0, 0.15, -0.09);  // the neck model's pivot-to-centre-eye (BodyGeometry defaults)
    const Eigen::Vector3d centripetal_head = kOmegaHead.cross(kOmegaHead.cross(n));
    const Eigen::Vector3d gyro_imu = kHeadFromImu.conjugate() * kOmegaHead;
    double worst_gyro = 0, worst_accel = 0, worst_truth = 0, worst_pos = 0;
    for (const auto& rec : log->records) {
        const double t = rec.sample.t_s;
        const Eigen::Quaterniond q = closedForm(t);
        const Eigen::Vector3d accel_imu =
            kHeadFromImu.conjugate() * (centripetal_head + q.conjugate() * (9.80665 * kUpWorld));
        worst_gyro = std::max(worst_gyro, (rec.sample.gyro_imu - gyro_imu).norm());
        worst_accel = std::max(worst_accel, (rec.sample.accel_imu - accel_imu).norm());
        REQUIRE(rec.gt_orientation);
        REQUIRE(rec.gt_position_m);
        worst_truth = std::max(worst_truth, angleBetween(*rec.gt_orientation, q * kHeadFromImu));
        worst_pos = std::max(worst_pos, (*rec.gt_position_m - (q * n - kQ0 * n)).norm());
    }
    // The sensors are quantised to 1e-4 units (half a step per axis); the truth is written to 9 digits.
    CHECK(worst_gyro < 1.0e-4);
    CHECK(worst_accel < 1.0e-4);
    CHECK(worst_truth < 1e-6);
    CHECK(worst_pos < 1e-6);
    // A --seconds longer than the trace is an error; a shorter one is honoured.
    const auto longer = riftlab::test::runShell(simCommand("--trajectory " + (dir() / "const_rate.csv").string() +
                                                           " --seconds 6 --out " + (dir() / "o2.csv").string()));
    CHECK(longer.exit_code == 2);
    CHECK(longer.output.find("longer than the trajectory") != std::string::npos);
    const auto shorter = riftlab::test::runShell(simCommand("--trajectory " + (dir() / "const_rate.csv").string() +
                                                            " --seconds 2 --out " + (dir() / "o3.csv").string()));
    CHECK(shorter.exit_code == 0);
    CHECK(shorter.output.find("wrote 2000 samples") != std::string::npos);
    // --scenario and --trajectory together are refused.
    CHECK(riftlab::test::runShell(simCommand("--trajectory " + (dir() / "const_rate.csv").string() +
                                             " --scenario nod --out " + (dir() / "o4.csv").string()))
              .exit_code == 2);
}

TEST_CASE("sim --trajectory: bad traces exit 2 naming the file and line", "[sim][trajectory]") {
    const std::string h = "t_s,qw,qx,qy,qz\n";
    const std::string ok = "0.000,1,0,0,0\n0.017,1,0,0,0\n";
    struct Case {
        std::string what, text, message;
    };
    const std::vector<Case> cases = {
        {"missing header", ok, "bad.csv:1: no header 't_s,qw,qx,qy,qz'"},
        {"NaN quaternion", h + ok + "0.034,1,nan,0,0\n", "bad.csv:4: the quaternion is not finite"},
        {"non-unit quaternion", h + ok + "0.034,1,0.1,0,0\n", "bad.csv:4: the quaternion's norm is 1.00499, not 1"},
        {"time going back", h + ok + "0.010,1,0,0,0\n", "bad.csv:4: time goes back"},
        {"gap over 0.5 s", h + ok + "0.600,1,0,0,0\n", "bad.csv:4: a gap of 0.583 s"},
        {"fewer than 2 samples", h + "0.000,1,0,0,0\n", "bad.csv:2: 1 sample(s): a trajectory needs at least 2"},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        write(dir() / "bad.csv", c.text);
        const auto r = riftlab::test::runShell(
            simCommand("--trajectory " + (dir() / "bad.csv").string() + " --out " + (dir() / "never.csv").string()));
        INFO(r.output);
        CHECK(r.exit_code == 2);
        CHECK(r.output.find(c.message) != std::string::npos);
        CHECK_FALSE(fs::exists(dir() / "never.csv"));
    }
    const auto missing = riftlab::test::runShell(
        simCommand("--trajectory " + (dir() / "nope.csv").string() + " --out " + (dir() / "never.csv").string()));
    CHECK(missing.exit_code == 1);
    CHECK(missing.output.find("cannot open the trajectory") != std::string::npos);
}
