// The display orientation: continuous from the first frame, corrections no faster than the bound, north found
// without a step, and gyro bias learning that never absorbs a correction.
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/tracker/fusion/sim_imu.hpp"
#include "tracker/fusion/display_orientation.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/sim/head_motion.hpp"
#include "tracker/sim/imu_model.hpp"
#include "tracker/tracker.hpp"

using namespace riftlab;
using namespace riftlab::tracker;
using riftlab::test::SimImu;
using riftlab::test::yawOf;
using riftlab::test::yawPitch;

namespace {

// Largest per-sample rotation of the display beyond the gyro integration, relative to its bound (1 = at the bound).
struct StepWatch {
    double worst_ratio = 0.0;
    double worst_rad = 0.0;
    void add(const Eigen::Quaterniond& before, const Eigen::Vector3d& omega, double dt, const Eigen::Quaterniond& after,
             const DisplayParams& p) {
        const double c = rotationAngle(after * (before * quatFromRotationVector(omega * dt)).conjugate());
        const double b = DisplayOrientation::boundRadS(p, omega.norm()) * dt;
        worst_rad = std::max(worst_rad, c);
        if (b > 0.0) worst_ratio = std::max(worst_ratio, c / b);
    }
};

}  // namespace

TEST_CASE("the bound is the still rate plus a fraction of the head speed, capped", "[display]") {
    const DisplayParams p;
    CHECK(DisplayOrientation::boundRadS(p, 0.0) == Approx(0.5 * kDegToRad));
    CHECK(DisplayOrientation::boundRadS(p, 20.0 * kDegToRad) == Approx(1.5 * kDegToRad));
    CHECK(DisplayOrientation::boundRadS(p, 200.0 * kDegToRad) == Approx(3.0 * kDegToRad));
    CHECK(DisplayOrientation::boundRadS(p, std::nan("")) == Approx(0.5 * kDegToRad));
}

TEST_CASE("the limiter leaves the gyro's share of the bound unused", "[display]") {
    const DisplayParams p;  // margin 0.003 of the speed
    CHECK(DisplayOrientation::correctionBoundRadS(p, 0.0) == Approx(0.5 * kDegToRad));
    CHECK(DisplayOrientation::correctionBoundRadS(p, 20.0 * kDegToRad) == Approx((1.5 - 0.06) * kDegToRad));
    CHECK(DisplayOrientation::correctionBoundRadS(p, 200.0 * kDegToRad) == Approx((3.0 - 0.6) * kDegToRad));
    CHECK(DisplayOrientation::correctionBoundRadS(p, 2000.0 * kDegToRad) == 0.0);  // never negative
    CHECK(DisplayOrientation::correctionBoundRadS(p, std::nan("")) == Approx(0.5 * kDegToRad));
    // What one update applies: turning at 200 deg/s with a large error pending, exactly that bound per step.
    DisplayOrientation d(p);
    const double dt = 1e-3;
    for (int i = 0; i < 100; ++i) d.update(dt, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), 0.0);
    const Eigen::Vector3d omega(0.0, 200.0 * kDegToRad, 0.0);
    const Eigen::Quaterniond before = d.worldFromImu();
    const Eigen::Quaterniond filter =
        quatFromAxisAngle(Eigen::Vector3d::UnitX(), 0.2) * before * quatFromRotationVector(omega * dt);
    d.update(dt, omega, filter, 0.0);
    CHECK(d.lastBoundRadS() == Approx(2.4 * kDegToRad));
    CHECK(d.lastCorrectionRad() == Approx(2.4 * kDegToRad * dt));
    CHECK(rotationAngle(d.worldFromImu() * (before * quatFromRotationVector(omega * dt)).conjugate()) ==
          Approx(2.4 * kDegToRad * dt));
}

TEST_CASE("a start facing away from north produces no display step", "[display]") {
    for (const double yaw : {2.0, -2.8, 1.2}) {  // 115, -160 and 69 deg from north
        SimImu sim;
        const Eigen::Quaterniond truth = yawPitch(yaw, 0.1);
        sim.world_from_imu = [&](double) { return truth; };
        Tracker tracker;
        StepWatch watch;
        tracker.addSample(sim.sample(0));
        const double start_heading = yawOf(tracker.displayWorldFromHead());
        for (long i = 1; i <= 20000; ++i) {  // 20 s: north is found after the first field's 5 s
            const Eigen::Quaterniond before = tracker.display().worldFromImu();
            tracker.addSample(sim.sample(i));
            const auto& fd = tracker.fusion().diagnostics();
            if (i > 100)
                watch.add(before, tracker.fusion().angularVelocityImu(), fd.dt_s, tracker.display().worldFromImu(), {});
        }
        INFO("start yaw " << yaw / kDegToRad << " deg");
        // The absolute estimate found north (it jumped); the display kept the heading it started with.
        CHECK(angleBetween(tracker.absoluteWorldFromHead(), truth) < 0.5 * kDegToRad);
        CHECK(std::abs(std::remainder(yawOf(tracker.displayWorldFromHead()) - start_heading, 2 * kPi)) <
              0.2 * kDegToRad);
        CHECK(watch.worst_ratio <= 1.0 + 1e-6);
        CHECK(watch.worst_rad < 0.001 * kDegToRad);  // still: 0.5 deg/s is 0.0005 deg per 1 ms sample
    }
}

TEST_CASE("a 30 deg heading error is removed no faster than the bound", "[display]") {
    DisplayParams p;
    DisplayOrientation d(p);
    const double dt = 1e-3;
    const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
    for (int i = 0; i < 1000; ++i) d.update(dt, Eigen::Vector3d::Zero(), level, 0.0);  // settled at identity
    const Eigen::Quaterniond corrected = quatFromAxisAngle(kUpWorld, 30.0 * kDegToRad);
    StepWatch watch;
    // 20 s still: at most 0.5 deg/s, so 10 deg of the 30.
    for (int i = 0; i < 20000; ++i) {
        const Eigen::Quaterniond before = d.worldFromImu();
        d.update(dt, Eigen::Vector3d::Zero(), corrected, 0.0);
        watch.add(before, Eigen::Vector3d::Zero(), dt, d.worldFromImu(), p);
    }
    CHECK(watch.worst_ratio <= 1.0 + 1e-9);
    CHECK(angleBetween(d.worldFromImu(), corrected) == Approx(20.0 * kDegToRad).margin(1e-6));
    // Turning at 60 deg/s about up (the filter turns the same way): 3.5 deg/s, capped at 3 deg/s, less the gyro's
    // 0.003 of the speed: 2.82 deg/s for 3 s.
    const Eigen::Vector3d omega(0.0, 60.0 * kDegToRad, 0.0);
    Eigen::Quaterniond filter = corrected;
    for (int i = 0; i < 3000; ++i) {
        filter = filter * quatFromRotationVector(omega * dt);
        const Eigen::Quaterniond before = d.worldFromImu();
        d.update(dt, omega, filter, 0.0);
        watch.add(before, omega, dt, d.worldFromImu(), p);
    }
    CHECK(watch.worst_ratio <= 1.0 + 1e-9);
    CHECK(angleBetween(d.worldFromImu(), filter) == Approx((20.0 - 3.0 * 2.82) * kDegToRad).margin(1e-4));
    // And it does close: still for another 30 s.
    for (int i = 0; i < 30000; ++i) d.update(dt, Eigen::Vector3d::Zero(), filter, 0.0);
    CHECK(angleBetween(d.worldFromImu(), filter) < 1e-9);
    CHECK(d.pendingErrorRad() == 0.0);
}

TEST_CASE("finding north moves the heading origin, never the display", "[display]") {
    DisplayOrientation d;
    const double dt = 1e-3;
    for (int i = 0; i < 1000; ++i) d.update(dt, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), 0.0);
    // The filter turns 120 deg about up in one step, all of it north-finding.
    const double jump = 120.0 * kDegToRad;
    d.update(dt, Eigen::Vector3d::Zero(), quatFromAxisAngle(kUpWorld, jump), jump);
    CHECK(angleBetween(d.worldFromImu(), Eigen::Quaterniond::Identity()) < 1e-12);
    CHECK(d.headingOffsetRad() == Approx(-jump));
    CHECK(d.pendingErrorRad() < 1e-12);
}

TEST_CASE("the displayed pose is levelled before it is shown", "[display]") {
    SimImu sim;
    const Eigen::Quaterniond truth = yawPitch(0.4, 0.3) * quatFromAxisAngle(Eigen::Vector3d::UnitZ(), -0.2);
    sim.world_from_imu = [&](double) { return truth; };
    Tracker tracker;
    for (long i = 0; i <= 60; ++i) tracker.addSample(sim.sample(i));  // past the 50 ms settle time
    const Eigen::Vector3d up_shown = tracker.displayWorldFromHead().conjugate() * kUpWorld;
    const Eigen::Vector3d up_true = truth.conjugate() * kUpWorld;
    CHECK(std::acos(std::clamp(up_shown.dot(up_true), -1.0, 1.0)) < 0.01 * kDegToRad);
}

TEST_CASE("finding north is not read as bias", "[display][fusion]") {
    // Ideal sensors, the head facing 120 deg from north and moving (never at rest): north is found with a large yaw
    // correction, which must not be read as gyro bias (the bias in motion reads the residual's slope, never its
    // size).
    SimImu sim;
    sim.world_from_imu = [](double t) { return yawPitch(2.1 + 0.3 * std::sin(0.9 * t), 0.25 * std::sin(1.3 * t)); };
    Fusion f;
    double worst_bias = 0.0;
    double largest_yaw_step = 0.0;
    for (long i = 0; i <= 60000; ++i) {
        f.update(sim.sample(i));
        worst_bias = std::max(worst_bias, f.state().gyro_bias_imu.norm());
        largest_yaw_step = std::max(largest_yaw_step, std::abs(f.diagnostics().yaw_correction_rad));
    }
    INFO("largest yaw correction " << largest_yaw_step / kDegToRad << " deg, largest bias " << worst_bias / kDegToRad
                                   << " deg/s");
    CHECK(largest_yaw_step > 30.0 * kDegToRad);  // the correction did happen
    CHECK(worst_bias < 0.02 * kDegToRad);
}

TEST_CASE("a hard-iron re-fit moves the view's heading origin to where the absolute estimate converges", "[display]") {
    // The simulated DK1 with its board field (uncalibrated hard iron) as the only sensor error beyond noise: north is
    // first taken under a wrong offset, then the on-line fit applies and the origin is rebooked. The view, heading
    // aligned once at 0.5 s, must then be as right as the absolute estimate (the booked 1/n mean of headings under
    // the wrong offset left a constant 3.0 deg here before).
    auto motion = sim::makeScenario("fast_back_and_forth", 60.0, 1);
    REQUIRE(motion.ok());
    sim::ImuModelParams p;
    p.gyro.bias_rad_s = p.gyro.bias_tempco_rad_s_c = p.gyro.scale_error = p.gyro.cross_axis = 0.0;
    p.accel.bias_m_s2 = p.accel.scale_error = p.accel.cross_axis = 0.0;
    p.mag.soft_iron = 0.0;
    sim::SimulatedImu imu(std::move(*motion), p, 1);
    Tracker tracker;
    double align_rad = 0.0;
    bool aligned = false;
    double display_sum = 0.0, absolute_sum = 0.0;
    long n = 0;
    for (long i = 0; i < 60000; ++i) {
        const ImuSample s = imu.next();
        tracker.addSample(s);
        const Eigen::Quaterniond truth = imu.truth().world_from_head;
        const Eigen::Quaterniond shown = tracker.displayWorldFromHead();
        if (!aligned && s.t_s >= 0.5) {
            align_rad = yawOf(canonical(truth * shown.conjugate()));
            aligned = true;
        }
        if (s.t_s < 30.0) continue;
        display_sum += angleBetween(quatFromAxisAngle(kUpWorld, align_rad) * shown, truth);
        absolute_sum += angleBetween(tracker.absoluteWorldFromHead(), truth);
        ++n;
    }
    REQUIRE(n > 0);
    const double display_deg = display_sum / n * kRadToDeg, absolute_deg = absolute_sum / n * kRadToDeg;
    INFO("after 30 s: display " << display_deg << " deg, absolute " << absolute_deg << " deg; re-fits "
                                << tracker.fusion().diagnostics().mag_online_resets);
    CHECK(tracker.fusion().diagnostics().mag_online_resets >= 1);  // the re-fit did happen
    CHECK(absolute_deg < 1.0);
    CHECK(display_deg < absolute_deg + 0.3);
}
