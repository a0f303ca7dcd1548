// Calibration: gyro eq. (4) with a temperature table, magnetometer ellipsoid fit and 4-point sphere fit.
#include <catch2/catch.hpp>
#include <random>

#include "tracker/calibration/gyro_calibration.hpp"
#include "tracker/calibration/mag_calibration.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/math.hpp"
#include "tracker/units.hpp"

using namespace riftlab;
using namespace riftlab::tracker;
using namespace riftlab::tracker::calibration;

namespace {

Eigen::Vector3d randomUnit(std::mt19937& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Eigen::Quaterniond randomRotation(std::mt19937& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

}  // namespace

TEST_CASE("gyro bias table interpolates linearly and holds at the ends", "[calibration]") {
    GyroCalibrationParams p;
    p.bias_imu = Eigen::Vector3d(9, 9, 9);
    p.bias_table = {{15.0, Eigen::Vector3d(0.0, 0.2, 0.0)}, {10.0, Eigen::Vector3d(0.1, 0.0, 0.0)},
                    {20.0, Eigen::Vector3d(0.0, 0.0, 0.4)}};
    const GyroCalibration g(p);
    CHECK(g.biasAt(12.5).isApprox(Eigen::Vector3d(0.05, 0.1, 0.0)));
    CHECK(g.biasAt(16.0).isApprox(Eigen::Vector3d(0.0, 0.16, 0.08)));
    CHECK(g.biasAt(0.0).isApprox(Eigen::Vector3d(0.1, 0.0, 0.0)));
    CHECK(g.biasAt(40.0).isApprox(Eigen::Vector3d(0.0, 0.0, 0.4)));
    CHECK(g.biasAt(std::nan("")).isApprox(p.bias_imu));  // unknown temperature: the constant
}

TEST_CASE("gyro calibration inverts K and falls back to identity when K is singular", "[calibration]") {
    GyroCalibrationParams p;
    p.scale = Eigen::Vector3d(1.1, 0.9, 1.0).asDiagonal();
    p.bias_imu = Eigen::Vector3d(0.01, 0.02, 0.03);
    const GyroCalibration g(p);
    const Eigen::Vector3d w(1.0, -2.0, 0.5);
    CHECK(g.apply(p.scale * w + p.bias_imu, 25.0).isApprox(w));
    p.scale.setZero();
    const GyroCalibration s(p);
    CHECK_FALSE(s.scaleInvertible());
    CHECK(s.apply(w + p.bias_imu, 25.0).isApprox(w));
}

TEST_CASE("the ellipsoid fit recovers a simulated hard and soft iron to 1 %", "[calibration]") {
    std::mt19937 rng(42);
    std::normal_distribution<double> noise(0.0, 0.002);  // gauss
    Eigen::Matrix3d soft;  // symmetric positive definite distortion
    soft << 1.15, 0.08, -0.05, 0.08, 0.92, 0.04, -0.05, 0.04, 1.03;
    const Eigen::Vector3d hard(0.31, -0.12, 0.22);
    const double field = 0.5;  // gauss
    std::vector<Eigen::Vector3d> samples;
    for (int i = 0; i < 2000; ++i) {
        samples.push_back(soft * (field * randomUnit(rng)) + hard +
                          Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
    auto fit = fitEllipsoid(samples);
    REQUIRE(fit.ok());
    CHECK((fit->calibration.hard_iron - hard).norm() < 0.01 * hard.norm());
    // soft_iron * soft = (radius / field) * I up to 1 %.
    const Eigen::Matrix3d prod = fit->calibration.soft_iron * soft / (fit->radius / field);
    CHECK((prod - Eigen::Matrix3d::Identity()).norm() < 0.01);
    CHECK(fit->rms_residual_rel < 0.01);
    // Corrected samples lie on a sphere.
    for (int i = 0; i < 10; ++i) {
        CHECK(fit->calibration.apply(samples[static_cast<std::size_t>(i)]).norm() == Approx(fit->radius).epsilon(0.02));
    }
}

TEST_CASE("the ellipsoid fit refuses too few or degenerate samples", "[calibration]") {
    std::vector<Eigen::Vector3d> few(5, Eigen::Vector3d(1, 2, 3));
    CHECK_FALSE(fitEllipsoid(few).ok());
    std::vector<Eigen::Vector3d> flat;
    for (int i = 0; i < 100; ++i) flat.emplace_back(std::cos(i * 0.1), std::sin(i * 0.1), 0.0);  // one circle
    CHECK_FALSE(fitEllipsoid(flat).ok());
    std::vector<Eigen::Vector3d> nans(20, Eigen::Vector3d(std::nan(""), 0, 0));
    CHECK_FALSE(fitEllipsoid(nans).ok());
}

TEST_CASE("the 4-point sphere fit recovers an offset; coplanar points give none", "[calibration]") {
    const Eigen::Vector3d c(0.2, -0.1, 0.35);
    const std::array<Eigen::Vector3d, 4> p{c + 0.5 * Eigen::Vector3d(1, 0, 0), c + 0.5 * Eigen::Vector3d(0, 1, 0),
                                           c + 0.5 * Eigen::Vector3d(0, 0, 1),
                                           c + 0.5 * Eigen::Vector3d(-1, -1, -1).normalized()};
    const auto fit = sphereCenterFrom4(p);
    REQUIRE(fit.has_value());
    CHECK((*fit - c).norm() < 1e-12);
    const std::array<Eigen::Vector3d, 4> flat{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                              Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, -1, 0)};
    CHECK_FALSE(sphereCenterFrom4(flat).has_value());
}

TEST_CASE("the 4-point collector applies the separation rules and finds the offset in use", "[calibration]") {
    std::mt19937 rng(3);
    const Eigen::Vector3d field_world(0.0, -0.4, -0.2);
    const Eigen::Vector3d hard(0.12, 0.05, -0.08);
    FourPointCollector c;
    // Nearby orientations are refused.
    CHECK_FALSE(c.add(Eigen::Quaterniond::Identity(), field_world + hard));
    CHECK_FALSE(c.add(quatFromAxisAngle(Eigen::Vector3d::UnitY(), 0.1), field_world + hard));
    CHECK(c.pointCount() == 1);
    int samples = 0;
    while (!c.result() && samples < 10000) {
        const Eigen::Quaterniond q = randomRotation(rng);
        c.add(q, q.conjugate() * field_world + hard);
        ++samples;
    }
    REQUIRE(c.result().has_value());
    CHECK((*c.result() - hard).norm() < 0.01 * hard.norm());
    CHECK(c.fitsDone() == 1);
}

TEST_CASE("Fusion with mag auto-calibration learns a hard-iron offset", "[calibration][fusion]") {
    FusionParams p;
    p.mag_auto_calibration = true;
    Fusion f(p);
    const Eigen::Vector3d field_world(0.0, -0.4, -0.2);
    const Eigen::Vector3d hard(0.2, -0.1, 0.15);
    // Slowly tumbling device: feed samples whose orientation the filter tracks from the gyro.
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (int i = 0; i <= 60000 && !f.state().mag_auto_calibrated; ++i) {
        ImuSample s;
        s.t_s = i * 1e-3;
        // Tumbling about a changing axis (a fixed axis keeps the body-frame field on one circle: coplanar).
        const Eigen::Vector3d w(0.9 * std::sin(0.3 * s.t_s), 0.7, -0.5 * std::cos(0.2 * s.t_s));
        if (i > 0) q = q * quatFromRotationVector(w * 1e-3);
        s.gyro_imu = i > 0 ? w : Eigen::Vector3d::Zero();
        s.accel_imu = q.conjugate() * Eigen::Vector3d(0, kStandardGravity, 0);
        s.mag_imu = q.conjugate() * field_world + hard;
        f.update(s);
    }
    REQUIRE(f.state().mag_auto_calibrated);
    CHECK((f.state().mag_auto_calibration.hard_iron - hard).norm() < 0.05 * hard.norm());
    CHECK(f.diagnostics().mag_auto_fits >= 1);
}
