// `sim --trajectory`'s core (tracker/sim/trajectory.*): the checks of the CSV and the C2 curve on SO(3), against a
// rotation at constant rate about a tilted axis sampled at 59 Hz with jittered time stamps.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>

#include "tracker/frames.hpp"
#include "tracker/math.hpp"
#include "tracker/sim/imu_model.hpp"
#include "tracker/sim/random.hpp"
#include "tracker/sim/trajectory.hpp"

using namespace riftlab::tracker;
using namespace riftlab::tracker::sim;

namespace {

// world_from_head(t) = q0 exp(omega t), omega in the head frame (a constant body rate about a tilted axis).
const Eigen::Vector3d kOmegaHead = Eigen::Vector3d(0.3, 1.0, -0.4).normalized() * 2.5;  // rad/s
const Eigen::Quaterniond kQ0 = quatFromRotationVector(Eigen::Vector3d(0.2, -0.7, 0.35));

Eigen::Quaterniond closedForm(double t) { return kQ0 * quatFromRotationVector(kOmegaHead * t); }

// The trace as a CSV: 59 Hz, each time stamp jittered by up to +-3 ms, 6 s.
std::string jitteredTrace(double seconds = 6.0) {
    Rng rng(7);
    std::string csv = "t_s,qw,qx,qy,qz\n";
    char line[160];
    for (int i = 0; i * (1.0 / 59.0) <= seconds; ++i) {
        double t = i == 0 ? 0.0 : i / 59.0 + rng.uniform(-0.003, 0.003);
        t = std::round(t * 1e6) * 1e-6;  // as written (%.6f), so the quaternion is the closed form's at it
        const Eigen::Quaterniond q = closedForm(t);
        std::snprintf(line, sizeof line, "%.6f,%.12f,%.12f,%.12f,%.12f\n", t, q.w(), q.x(), q.y(), q.z());
        csv += line;
    }
    return csv;
}

}  // namespace

TEST_CASE("trajectory: the C2 curve reproduces a constant rate about a tilted axis from a jittered 59 Hz trace",
          "[sim][trajectory]") {
    auto samples = parseTrajectoryCsv(jitteredTrace(), "trace.csv");
    REQUIRE(samples.ok());
    auto spline = OrientationSpline::fit(*samples);
    REQUIRE(spline.ok());
    CHECK(spline->stepS() == Approx(1.0 / 59.0).epsilon(0.05));
    const double t_end = samples->back().t_s;
    for (double t = 0.0; t <= t_end; t += 0.0007) {
        INFO("t " << t);
        CHECK(rotationAngle(spline->at(t).conjugate() * closedForm(t)) < 1e-9);  // atan2: no acos floor
    }
}

TEST_CASE(
    "trajectory: the ideal DK1 on it reads the closed-form gyro, gravity plus the neck's centripetal "
    "acceleration, and the truth",
    "[sim][trajectory]") {
    auto samples = parseTrajectoryCsv(jitteredTrace(), "trace.csv");
    REQUIRE(samples.ok());
    auto spline = OrientationSpline::fit(*samples);
    REQUIRE(spline.ok());
    HeadMotion m;
    m.head_trajectory = std::make_shared<const OrientationSpline>(*spline);
    ImuModelParams p;
    p.errors_enabled = false;
    p.quantize = false;
    SimulatedImu imu(m, p, 1);
    // The eye sits at n = (0, vertical, -forward) from the neck pivot, which stays still: a_world = R w x (w x n).
    const Eigen::Vector3d n(0.0, m.body.neck_to_eye_vertical_m, -m.body.neck_to_eye_forward_m);
    const Eigen::Vector3d centripetal_head = kOmegaHead.cross(kOmegaHead.cross(n));
    const Eigen::Vector3d eye0 = closedForm(0.0) * n;
    for (int i = 0; i < 5900; ++i) {
        const ImuSample s = imu.next();
        const double t = s.t_s;
        INFO("t " << t);
        const Eigen::Quaterniond q = closedForm(t);
        CHECK((s.gyro_imu - kHeadFromImu.conjugate() * kOmegaHead).norm() < 1e-7);
        const Eigen::Vector3d specific_head = centripetal_head + q.conjugate() * (9.80665 * kUpWorld);
        CHECK((s.accel_imu - kHeadFromImu.conjugate() * specific_head).norm() < 1e-5);
        CHECK(rotationAngle(imu.truth().world_from_head.conjugate() * q) < 1e-9);
        CHECK((imu.truth().position_world - (q * n - eye0)).norm() < 1e-9);
    }
}

TEST_CASE("trajectory: bad traces are refused naming the line", "[sim][trajectory]") {
    const std::string h = "t_s,qw,qx,qy,qz\n";
    const std::string ok = "0.00,1,0,0,0\n0.02,1,0,0,0\n";
    struct Case {
        std::string what, text, message;
    };
    const std::vector<Case> cases = {
        {"no header", "0.00,1,0,0,0\n0.02,1,0,0,0\n", "t.csv:1: no header"},
        {"empty", "", "t.csv:1: no header"},
        {"a column missing from the header", "t_s,qw,qx,qy\n0,1,0,0\n", "t.csv:1: no header"},
        {"NaN quaternion", h + ok + "0.04,nan,0,0,0\n", "t.csv:4: the quaternion is not finite"},
        {"non-unit quaternion", h + ok + "0.04,0.9,0,0,0\n", "t.csv:4: the quaternion's norm is 0.9, not 1"},
        {"time goes back", h + ok + "0.01,1,0,0,0\n", "t.csv:4: time goes back: t_s 0.01 after 0.02 (line 3)"},
        {"time stands still", h + ok + "0.02,1,0,0,0\n", "t.csv:4: time does not advance"},
        {"a gap over 0.5 s", h + ok + "0.60,1,0,0,0\n", "t.csv:4: a gap of 0.58 s after t_s 0.02 (at most 0.5 s)"},
        {"one sample", h + "0.00,1,0,0,0\n", "t.csv:2: 1 sample(s): a trajectory needs at least 2"},
        {"no samples", h, "t.csv:1: 0 sample(s)"},
        {"not a number", h + ok + "0.04,1,x,0,0\n", "t.csv:4: column qx: 'x' is not a number"},
        {"a short line", h + ok + "0.04,1,0\n", "t.csv:4: no value in column qy"},
        {"a 20 Hz trace", h + "0,1,0,0,0\n0.05,1,0,0,0\n0.1,1,0,0,0\n",
         "t.csv:4: the median sample rate is 20 Hz, under 30 Hz"},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        auto r = parseTrajectoryCsv(c.text, "t.csv");
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().code == riftlab::ErrorCode::kParse);
        INFO(r.error().message);
        CHECK(r.error().message.find(c.message) != std::string::npos);
    }
    // A tolerable norm is normalised, the sign is made continuous, extra columns and CRLF are fine.
    auto r = parseTrajectoryCsv("extra,t_s,qx,qy,qz,qw\r\n1,0,0,0,0,1.0005\r\n1,0.02,0,0,0,-1\r\n", "t.csv");
    REQUIRE(r.ok());
    REQUIRE(r->size() == 2);
    CHECK((*r)[0].world_from_head.norm() == Approx(1.0));
    CHECK((*r)[1].world_from_head.w() == Approx(1.0));
}
