// Calibration: gyro eq. (4) with a temperature table, magnetometer ellipsoid fit and 4-point sphere fit.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "tests/tracker/fusion/sim_imu.hpp"
#include "tracker/calibration/gyro_calibration.hpp"
#include "tracker/calibration/mag_calibration.hpp"
#include "tracker/calibration/online_hard_iron.hpp"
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
    p.bias_table = {{15.0, Eigen::Vector3d(0.0, 0.2, 0.0)},
                    {10.0, Eigen::Vector3d(0.1, 0.0, 0.0)},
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
    Eigen::Matrix3d soft;                                // symmetric positive definite distortion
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

namespace {

// Readings of a tumbling sensor (rotations about a changing axis) with a hard-iron offset, fed to the on-line fit.
calibration::OnlineHardIronEstimate fitTumbling(const Eigen::Vector3d& hard, bool yaw_only, double noise_rel,
                                                const Eigen::Vector3d& prior) {
    const Eigen::Vector3d field_world(0.0, -0.4, -0.2);
    calibration::OnlineHardIronParams p;
    calibration::OnlineHardIronState st;
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, noise_rel * field_world.norm());
    for (int i = 0; i < 3000; ++i) {  // 30 s at 100 Hz
        const double t = i * 0.01;
        const Eigen::Quaterniond q =
            yaw_only ? quatFromAxisAngle(Eigen::Vector3d::UnitY(), 1.5 * std::sin(0.4 * t))
                     : quatFromRotationVector(
                           Eigen::Vector3d(0.9 * std::sin(0.3 * t), 1.5 * std::sin(0.4 * t), 0.6 * std::cos(0.25 * t)));
        const Eigen::Vector3d y =
            q.conjugate() * field_world + hard + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        calibration::addOnlineHardIron(st, p, q, y, 0.01);
    }
    return calibration::solveOnlineHardIron(st, p, prior);
}

}  // namespace

TEST_CASE("the on-line hard-iron fit recovers an offset from rotations alone", "[calibration]") {
    const Eigen::Vector3d hard(0.2, -0.1, 0.15);
    const auto e = fitTumbling(hard, false, 0.0, Eigen::Vector3d::Zero());
    INFO("estimate " << e.hard_iron_imu.transpose() << " spread " << e.spread << " residual " << e.residual_rel);
    CHECK((e.hard_iron_imu - hard).norm() < 0.01 * hard.norm());
    CHECK((e.field_world - Eigen::Vector3d(0.0, -0.4, -0.2)).norm() < 0.01 * 0.447);
    CHECK(e.usable);
    CHECK(e.residual_rel < 1e-3);
    // With 2 % noise per reading the estimate is still within 2 % of the field.
    const auto noisy = fitTumbling(hard, false, 0.02, Eigen::Vector3d::Zero());
    CHECK((noisy.hard_iron_imu - hard).norm() < 0.02 * 0.447);
    CHECK(noisy.usable);
}

TEST_CASE("the on-line hard-iron fit keeps its prior along an axis the rotations do not observe", "[calibration]") {
    // Turning about the vertical only: the offset along it is not observable, the horizontal ones are.
    const Eigen::Vector3d hard(0.2, -0.1, 0.15);
    const auto e = fitTumbling(hard, true, 0.0, Eigen::Vector3d::Zero());
    INFO("estimate " << e.hard_iron_imu.transpose() << " spread " << e.spread);
    CHECK(std::abs(e.hard_iron_imu.x() - hard.x()) < 0.01 * hard.norm());
    CHECK(std::abs(e.hard_iron_imu.z() - hard.z()) < 0.01 * hard.norm());
    CHECK(std::abs(e.hard_iron_imu.y()) < 0.02 * hard.norm());  // the prior (0), not the true -0.1
    CHECK(e.spread > 0.05);                                     // two axes observed (x and z)
    // Without any rotation nothing is observable: not usable.
    calibration::OnlineHardIronState still;
    for (int i = 0; i < 3000; ++i) {
        calibration::addOnlineHardIron(still, {}, Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.3, -0.5, -0.05),
                                       0.01);
    }
    const auto none = calibration::solveOnlineHardIron(still, {}, Eigen::Vector3d::Zero());
    CHECK_FALSE(none.usable);
    CHECK(none.spread < 1e-6);
}

TEST_CASE("the on-line hard-iron fit refuses readings that one earth field and one offset cannot explain",
          "[calibration]") {
    // A field that changes with time (a magnet moving in the room) does not fit: large residual, not usable.
    calibration::OnlineHardIronState st;
    for (int i = 0; i < 3000; ++i) {
        const double t = i * 0.01;
        const Eigen::Quaterniond q = quatFromRotationVector(
            Eigen::Vector3d(0.9 * std::sin(0.3 * t), 1.5 * std::sin(0.4 * t), 0.6 * std::cos(0.25 * t)));
        const Eigen::Vector3d field_world(0.3 * std::sin(0.7 * t), -0.4, -0.2);
        calibration::addOnlineHardIron(st, {}, q, q.conjugate() * field_world, 0.01);
    }
    const auto e = calibration::solveOnlineHardIron(st, {}, Eigen::Vector3d::Zero());
    INFO("residual " << e.residual_rel);
    CHECK(e.residual_rel > 0.1);
    CHECK_FALSE(e.usable);
}

namespace {

// Heading RMS (deg) over 60..300 s of a head looking around with an uncalibrated magnetometer (offset of
// offset_rel times the field) and a small gyro bias, magnetometer on with `p`, and with it off.
std::pair<double, double> uncalibratedRun(double offset_rel, const FusionParams& p) {
    riftlab::test::SimImu sim;
    sim.world_from_imu = [](double t) {
        return riftlab::test::yawPitch(2.0 * std::sin(0.3 * t) + 0.5 * std::sin(1.1 * t), 0.5 * std::sin(0.7 * t));
    };
    sim.gyro_bias_imu = Eigen::Vector3d(0.0, 0.02, 0.0) * kDegToRad;
    const Eigen::Vector3d offset = Eigen::Vector3d(0.6, -0.5, 0.62).normalized() * offset_rel * sim.field_world.norm();
    FusionParams off = p;
    off.mag_enabled = false;
    Fusion f_on(p), f_off(off);
    double sum_on = 0.0, sum_off = 0.0;
    long n = 0;
    for (long i = 0; i <= 300000; ++i) {
        ImuSample s = sim.sample(i);
        s.mag_imu += offset;
        f_on.update(s);
        f_off.update(s);
        if (s.t_s < 60.0) continue;  // the fit's window filled and north taken again from the calibrated field
        const Eigen::Quaterniond q = sim.world_from_imu(s.t_s);
        const double e_on = riftlab::test::yawOf(f_on.worldFromImu() * q.conjugate());
        const double e_off = riftlab::test::yawOf(f_off.worldFromImu() * q.conjugate());
        sum_on += e_on * e_on;
        sum_off += e_off * e_off;
        ++n;
    }
    return {std::sqrt(sum_on / n) / kDegToRad, std::sqrt(sum_off / n) / kDegToRad};
}

}  // namespace

TEST_CASE("an uncalibrated magnetometer is calibrated on line and never does worse than no magnetometer",
          "[calibration][fusion]") {
    for (const double offset_rel : {0.15, 0.3, 1.0, 2.0}) {
        const auto [on, off] = uncalibratedRun(offset_rel, FusionParams{});
        INFO("offset " << offset_rel << " x field: heading RMS " << on << " deg with the magnetometer, " << off
                       << " deg without");
        CHECK(on < off);
        if (offset_rel >= 0.3) CHECK(on < 0.6);
    }
    // Without the on-line fit a 0.3 x field offset makes the magnetometer worse than none.
    FusionParams no_fit;
    no_fit.mag_online_hard_iron = false;
    no_fit.mag_startup_slow_readings = 0;
    const auto [on, off] = uncalibratedRun(0.3, no_fit);
    INFO("without the on-line fit: " << on << " deg, magnetometer off " << off << " deg");
    CHECK(on > off);
}
