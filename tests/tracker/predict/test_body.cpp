// Neck model (eq. 13) geometry, the torso solver of eqs. (15)-(16) and the double-integration baseline.
#include <catch2/catch.hpp>
#include <cmath>

#include "tracker/body/neck_model.hpp"
#include "tracker/body/torso_model.hpp"
#include "tracker/math.hpp"
#include "tracker/units.hpp"

using namespace riftlab;
using namespace riftlab::tracker;

TEST_CASE("neck model: pure yaw moves the centre eye on a horizontal circle", "[neck]") {
    NeckModelParams p;  // 0.15 m up, 0.09 m forward
    CHECK(centreEyeWorld(Eigen::Quaterniond::Identity(), p).norm() == 0.0);
    const Eigen::Vector3d rest_offset = neckToEyeHead(p);
    for (int deg = -180; deg <= 180; deg += 30) {
        const Eigen::Quaterniond q = quatFromAxisAngle(Eigen::Vector3d::UnitY(), deg * kDegToRad);
        const Eigen::Vector3d e = centreEyeWorld(q, p) + rest_offset;  // relative to the pivot
        CHECK(e.y() == Approx(0.15));
        CHECK(std::hypot(e.x(), e.z()) == Approx(0.09));
    }
    // 90 deg to the left (+yaw): the eyes, 0.09 m in front of the pivot, swing to -X.
    const Eigen::Vector3d left = centreEyeWorld(quatFromAxisAngle(Eigen::Vector3d::UnitY(), kPi / 2), p);
    CHECK(left.x() == Approx(-0.09));
    CHECK(left.z() == Approx(0.09));
}

TEST_CASE("neck model: looking down moves the eyes forward and down on the pivot sphere", "[neck]") {
    NeckModelParams p;
    const double r = std::hypot(0.15, 0.09);
    const Eigen::Quaterniond down = quatFromAxisAngle(Eigen::Vector3d::UnitX(), -30 * kDegToRad);
    const Eigen::Vector3d e = centreEyeWorld(down, p) + neckToEyeHead(p);
    CHECK(e.norm() == Approx(r));
    CHECK(e.y() < 0.15);
    CHECK(e.z() < -0.09);
}

TEST_CASE("eyes are IPD apart, left at -X, and turn with the head", "[neck]") {
    NeckModelParams p;
    p.ipd_m = 0.064;
    const Eigen::Quaterniond q = quatFromAxisAngle(Eigen::Vector3d::UnitY(), 0.7);
    const Eigen::Vector3d l = eyeWorld(q, Eye::kLeft, p), r = eyeWorld(q, Eye::kRight, p);
    CHECK((r - l).norm() == Approx(0.064));
    CHECK(((r - l).normalized() - q * Eigen::Vector3d::UnitX()).norm() < 1e-12);
    CHECK(eyeInHead(Eye::kLeft, p).x() == Approx(-0.032));
    p.enabled = false;
    CHECK(centreEyeWorld(q, p).norm() == 0.0);
}

TEST_CASE("torso solver: velocities the torso can produce are recovered exactly", "[torso]") {
    const Eigen::Vector3d r1(0.1, 0.5, -0.2);
    const Eigen::Vector3d w1(0.3, -0.7, 1.1);
    // Only the part of w1 orthogonal to r1 is observable (rotation about r1 moves nothing).
    const Eigen::Vector3d w1_perp = w1 - r1 * (r1.dot(w1) / r1.squaredNorm());
    const TorsoRateSolution s = solveTorsoRate(r1, w1.cross(r1));
    CHECK((s.omega_torso_world - w1_perp).norm() < 1e-12);
    CHECK((s.b_projected - w1.cross(r1)).norm() < 1e-12);
}

TEST_CASE("torso solver: the part of b along the torso is projected away", "[torso]") {
    const Eigen::Vector3d r1(0.0, 0.55, 0.0);
    const Eigen::Vector3d b(0.2, 0.4, -0.1);  // 0.4 m/s along the torso cannot come from rotating it
    const TorsoRateSolution s = solveTorsoRate(r1, b);
    CHECK(s.b_projected.y() == Approx(0.0).margin(1e-15));
    CHECK(s.b_projected.x() == Approx(0.2));
    CHECK((s.omega_torso_world.cross(r1) - s.b_projected).norm() < 1e-12);  // A omega1 = b_A
    CHECK(s.omega_torso_world.dot(r1) == Approx(0.0).margin(1e-15));        // minimum norm
}

TEST_CASE("torso model follows a pure torso lean from exact accelerations", "[torso]") {
    // Torso leans forward about +X: theta(t) = -0.3 (1 - cos(pi t)) / 2 over 1 s, head fixed on the torso.
    TorsoParams tp;
    tp.upright_gain_1_s = 0.0;
    tp.velocity_damping_1_s = 0.0;
    NeckModelParams np;
    TorsoModel m(tp, np);
    const Eigen::Vector3d l_t(0.0, tp.torso_length_m, 0.0), n = neckToEyeHead(np);
    auto q = [](double t) { return quatFromAxisAngle(Eigen::Vector3d::UnitX(), -0.15 * (1.0 - std::cos(kPi * t))); };
    auto eye = [&](double t) -> Eigen::Vector3d { return q(t) * (l_t + n); };
    const double dt = 1e-3, h = 1e-4;
    for (int i = 0; i <= 1000; ++i) {
        const double t = i * dt;
        const Eigen::Vector3d acc = (eye(t + h) - 2 * eye(t) + eye(t - h)) / (h * h);
        const double rate = -0.15 * kPi * std::sin(kPi * t);
        m.update(i == 0 ? 0.0 : dt, q(t), Eigen::Vector3d(rate, 0, 0), acc);
    }
    const Eigen::Vector3d truth = eye(1.0) - eye(0.0);
    CHECK((m.positionWorld() - truth).norm() < 0.01);
    CHECK(truth.norm() > 0.2);  // the motion is large compared with the tolerance
}

TEST_CASE("double integration of a constant acceleration is quadratic", "[torso]") {
    DoubleIntegrator d;
    for (int i = 0; i < 1000; ++i) d.update(1e-3, Eigen::Vector3d(0.1, 0, 0));
    CHECK(d.positionWorld().x() == Approx(0.5 * 0.1 * 1.0).epsilon(2e-3));
    CHECK(d.velocityWorld().x() == Approx(0.1).epsilon(1e-9));
    d.update(1e-3, Eigen::Vector3d(std::nan(""), 0, 0));
    CHECK(d.positionWorld().allFinite());
}
