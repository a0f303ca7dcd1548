// Fusion: gyro integration, tilt and yaw correction, bias estimation, rejection of bad samples.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "tests/support/matchers.hpp"
#include "tests/tracker/fusion/sim_imu.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/math.hpp"
#include "tracker/sim/head_motion.hpp"
#include "tracker/sim/imu_model.hpp"

using namespace riftlab;
using namespace riftlab::tracker;
using riftlab::test::IsNearRotation;
using riftlab::test::SimImu;
using riftlab::test::yawOf;
using riftlab::test::yawPitch;

namespace {

FusionParams gyroOnly() {
    FusionParams p;
    p.tilt_enabled = false;
    p.mag_enabled = false;
    p.rest_bias_enabled = false;
    p.motion_bias_enabled = false;
    return p;
}

double tiltErrorRad(const Fusion& f, const Eigen::Quaterniond& truth) {
    const Eigen::Vector3d up_est = f.worldFromImu().conjugate() * kUpWorld;
    const Eigen::Vector3d up_true = truth.conjugate() * kUpWorld;
    return std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0));
}

}  // namespace

TEST_CASE("constant-rate integration matches the closed form to 1e-9 rad over 1e6 steps", "[fusion]") {
    const Eigen::Vector3d omega(0.3, -0.2, 0.5);  // rad/s, body frame
    Fusion f(gyroOnly());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(0.5e-3, 1.5e-3);  // irregular spacing, s
    double t = 0.0;
    ImuSample s;
    s.gyro_imu = omega;
    s.accel_imu = Eigen::Vector3d(0, kStandardGravity, 0);
    s.t_s = t;
    f.update(s);  // first sample: start time, identity orientation
    for (int i = 0; i < 1000000; ++i) {
        t += jitter(rng);
        s.t_s = t;
        f.update(s);
    }
    const Eigen::Quaterniond expected = quatFromRotationVector(omega * t);  // q(t) = q0 * exp(omega t), q0 = I
    CHECK(angleBetween(f.worldFromImu(), expected) < 1e-9);
    CHECK(std::abs(f.worldFromImu().norm() - 1.0) < 1e-12);
    CHECK(f.angularVelocityImu().isApprox(omega));
    CHECK(f.diagnostics().samples == 1000001);
}

TEST_CASE("integration multiplies the body-frame rate on the right", "[fusion]") {
    Fusion f(gyroOnly());
    FusionState st;
    st.initialized = true;
    st.t_s = 0.0;
    st.world_from_imu = quatFromAxisAngle(Eigen::Vector3d::UnitY(), kPi / 2);  // imu X now points along world -Z
    f.setState(st);
    ImuSample s;
    s.t_s = 0.05;
    s.gyro_imu = Eigen::Vector3d(2.0, 0, 0);  // about imu X: 0.1 rad in 0.05 s
    f.update(s);
    const Eigen::Quaterniond expected = st.world_from_imu * quatFromAxisAngle(Eigen::Vector3d::UnitX(), 0.1);
    CHECK_THAT(f.worldFromImu(), IsNearRotation(expected, 1e-12));
    const Eigen::Quaterniond left = quatFromAxisAngle(Eigen::Vector3d::UnitX(), 0.1) * st.world_from_imu;
    CHECK(angleBetween(f.worldFromImu(), left) > 0.05);
}

TEST_CASE("a still, tilted device with a gyro bias converges to gravity and learns the bias", "[fusion]") {
    SimImu sim;
    const Eigen::Quaterniond truth =
        riftlab::test::yawPitch(0.4, 0.5) * quatFromAxisAngle(Eigen::Vector3d::UnitZ(), -0.3);
    sim.world_from_imu = [&](double) { return truth; };
    sim.gyro_bias_imu = Eigen::Vector3d(0.4, -0.3, 0.5) * kDegToRad;
    FusionParams p;
    p.mag_enabled = false;
    Fusion f(p);
    for (long i = 0; i <= 30000; ++i) f.update(sim.sample(i));
    CHECK(tiltErrorRad(f, truth) < 0.05 * kDegToRad);
    CHECK(f.diagnostics().at_rest);
    CHECK((f.state().gyro_bias_imu - sim.gyro_bias_imu).norm() < 0.005 * kDegToRad);
    // Without the rest estimate and tilt correction, the same bias tilts the estimate by about 0.7 deg/s.
    Fusion g(gyroOnly());
    for (long i = 0; i <= 30000; ++i) g.update(sim.sample(i));
    CHECK(angleBetween(g.worldFromImu(), f.worldFromImu()) > 10.0 * kDegToRad);
}

TEST_CASE("an injected tilt error decays as the gain predicts", "[fusion]") {
    SimImu sim;
    sim.world_from_imu = [](double) { return Eigen::Quaterniond::Identity(); };
    FusionParams p = gyroOnly();
    p.tilt_enabled = true;
    p.accel_lowpass_tau_s = 0.0;  // no averaging: alpha = dt / tau acts on each sample (eq. 10)
    p.tilt_tau_s = 2.0;
    Fusion f(p);
    for (long i = 0; i <= 100; ++i) f.update(sim.sample(i));
    FusionState st = f.state();
    const double e0 = 10.0 * kDegToRad;
    st.world_from_imu = quatFromAxisAngle(Eigen::Vector3d(1, 0, 1).normalized(), e0) * st.world_from_imu;
    f.setState(st);
    const double dt = sim.period_s;
    for (int seconds = 1; seconds <= 4; ++seconds) {
        for (long i = 101 + (seconds - 1) * 1000L; i < 101 + seconds * 1000L; ++i) f.update(sim.sample(i));
        const double predicted = e0 * std::pow(1.0 - dt / p.tilt_tau_s, 1000.0 * seconds);  // ~ e0 exp(-t/tau)
        INFO("after " << seconds << " s: " << tiltErrorRad(f, Eigen::Quaterniond::Identity()) * kRadToDeg
                      << " deg, predicted " << predicted * kRadToDeg);
        CHECK(tiltErrorRad(f, Eigen::Quaterniond::Identity()) == Approx(predicted).epsilon(0.01));
    }
}

TEST_CASE("with the default averaging an injected tilt error is removed within a few time constants", "[fusion]") {
    SimImu sim;
    sim.world_from_imu = [](double t) {
        return riftlab::test::yawPitch(0.8 * std::sin(0.7 * t), 0.3 * std::sin(1.3 * t));
    };
    // 5 s of motion, then a 5 deg tilt error injected.
    const auto injected = [&](bool motion_bias) {
        FusionParams p;
        p.mag_enabled = false;
        p.motion_bias_enabled = motion_bias;
        Fusion f(p);
        for (long i = 0; i <= 5000; ++i) f.update(sim.sample(i));
        FusionState st = f.state();
        st.world_from_imu = quatFromAxisAngle(Eigen::Vector3d::UnitX(), 5.0 * kDegToRad) * st.world_from_imu;
        f.setState(st);
        return f;
    };
    // The averaging alone (the bias in motion off: below, what it adds).
    Fusion f = injected(false);
    for (long i = 5001; i <= 8000; ++i) f.update(sim.sample(i));
    const double after3 = tiltErrorRad(f, sim.world_from_imu(8.0));
    for (long i = 8001; i <= 25000; ++i) f.update(sim.sample(i));
    const double after20 = tiltErrorRad(f, sim.world_from_imu(25.0));
    CHECK(after3 < 3.0 * kDegToRad);
    CHECK(after20 < 0.1 * kDegToRad);
    // With the bias in motion (the default) part of the removal is read as drift, a bias that the tilt residual then
    // takes back: bounded, and gone within a minute.
    Fusion g = injected(true);
    double worst_bias = 0.0;
    for (long i = 5001; i <= 65000; ++i) {
        g.update(sim.sample(i));
        worst_bias = std::max(worst_bias, g.state().gyro_bias_imu.norm());
    }
    INFO("largest bias " << worst_bias / kDegToRad << " deg/s, tilt error after 60 s "
                         << tiltErrorRad(g, sim.world_from_imu(65.0)) / kDegToRad << " deg");
    CHECK(worst_bias < 0.4 * kDegToRad);  // measured 0.30 deg/s for this 5 deg step
    CHECK(tiltErrorRad(g, sim.world_from_imu(65.0)) < 0.25 * kDegToRad);
}

TEST_CASE("a gyro bias about up is learned in motion from the magnetometer and the heading lag vanishes", "[fusion]") {
    SimImu sim;
    // Moving all the time (no rest), mostly about the vertical: the Y bias is invisible to tilt correction. The
    // heading residual's slope gives it (the bias in motion); without that estimate the magnetometer would hold the
    // heading at a steady lag of about bias * mag_tau_s (0.5 deg/s * 30 s = 15 deg), and the gyro alone drifts
    // without bound.
    sim.world_from_imu = [](double t) {
        return riftlab::test::yawPitch(1.2 * std::sin(0.5 * t), 0.2 * std::sin(0.9 * t));
    };
    const double bias = 0.5 * kDegToRad;
    sim.gyro_bias_imu = Eigen::Vector3d(0.0, bias, 0.0);
    FusionParams on;
    FusionParams off;
    off.mag_enabled = false;
    Fusion f_on(on);
    Fusion f_off(off);
    const long n = 300000;  // 300 s: ten yaw time constants
    double worst_late = 0.0;
    for (long i = 0; i <= n; ++i) {
        const ImuSample s = sim.sample(i);
        f_on.update(s);
        f_off.update(s);
        if (i > n / 2) {
            worst_late = std::max(worst_late, angleBetween(f_on.worldFromImu(), sim.world_from_imu(i * sim.period_s)));
        }
    }
    const Eigen::Quaterniond truth = sim.world_from_imu(static_cast<double>(n) * sim.period_s);
    INFO("worst heading error in the second half " << worst_late / kDegToRad << " deg, bias "
                                                   << f_on.state().gyro_bias_imu.transpose() / kDegToRad << " deg/s");
    CHECK(worst_late < 0.1 * bias * on.mag_tau_s);
    CHECK(angleBetween(f_off.worldFromImu(), truth) > 2.0 * bias * on.mag_tau_s);
    CHECK((f_on.state().gyro_bias_imu - sim.gyro_bias_imu).norm() < 0.05 * kDegToRad);
    CHECK(!f_on.diagnostics().at_rest);
    // Without the estimate in motion the lag is the old bias * mag_tau_s.
    FusionParams rest_only;
    rest_only.motion_bias_enabled = false;
    Fusion f_rest(rest_only);
    double worst_rest_only = 0.0;
    for (long i = 0; i <= n; ++i) {
        const ImuSample s = sim.sample(i);
        f_rest.update(s);
        if (i > n / 2) {
            worst_rest_only =
                std::max(worst_rest_only, angleBetween(f_rest.worldFromImu(), sim.world_from_imu(i * sim.period_s)));
        }
    }
    CHECK(worst_rest_only > 0.5 * bias * on.mag_tau_s);
    CHECK(f_rest.state().gyro_bias_imu.norm() == 0.0);
    CHECK(f_on.diagnostics().mag_used > n / 20);  // yaw steps run at 100 Hz (correction_interval_s)
    CHECK(f_on.diagnostics().mag_fields_accepted == 1);
}

TEST_CASE("a disturbed magnetometer is rejected and does not make the estimate worse than without it", "[fusion]") {
    SimImu sim;
    sim.world_from_imu = [](double t) {
        return riftlab::test::yawPitch(1.2 * std::sin(0.5 * t), 0.2 * std::sin(0.9 * t));
    };
    FusionParams on;
    FusionParams off;
    off.mag_enabled = false;
    Fusion f_on(on);
    Fusion f_off(off);
    double worst_on = 0.0, worst_off = 0.0;
    for (long i = 0; i <= 60000; ++i) {
        ImuSample s = sim.sample(i);
        const double t = s.t_s;
        if (t > 20.0 && t < 35.0) s.mag_imu += Eigen::Vector3d(0.9, -0.3, 0.4);  // a magnet next to the sensor
        f_on.update(s);
        f_off.update(s);
        if (t > 20.0) {
            const Eigen::Quaterniond q = sim.world_from_imu(t);
            // Compare heading changes since t = 20 s (mag off has an arbitrary heading).
            worst_on = std::max(
                worst_on, tiltErrorRad(f_on, q) + std::abs(riftlab::test::yawOf(f_on.worldFromImu() * q.conjugate())));
            worst_off = std::max(worst_off, tiltErrorRad(f_off, q));
        }
    }
    CHECK(f_on.diagnostics().mag_rejected > 1000);  // 15 s of 100 Hz yaw steps
    CHECK(worst_on < 1.0 * kDegToRad);
    CHECK(worst_off < 1.0 * kDegToRad);
}

namespace {

// Heading error of f against the truth, rad (mag on: the world is magnetic, so absolute).
double headingErrorRad(const Fusion& f, const Eigen::Quaterniond& truth) {
    return std::abs(riftlab::test::yawOf(f.worldFromImu() * truth.conjugate()));
}

// Whether a field reading would pass the norm and dip tests against the undisturbed field at orientation q.
bool passesNormAndDip(const Eigen::Vector3d& m_imu, const Eigen::Quaterniond& q, const Eigen::Vector3d& field_world,
                      const FusionParams& p) {
    const auto dip = [](const Eigen::Vector3d& v) { return std::asin(-v.normalized().dot(kUpWorld)); };
    return std::abs(m_imu.norm() - field_world.norm()) < p.mag_norm_threshold_rel * field_world.norm() &&
           std::abs(dip(q * m_imu) - dip(field_world)) < p.mag_dip_threshold_rad;
}

struct AttachedMagnetRun {
    double worst_heading_err_rad = 0.0;  // during and after the magnet (t > 20 s)
    long passing_samples = 0;            // disturbed samples that pass the norm and dip tests
};

// A magnet fixed to the head from t = 20 s to 80 s: its field turns with the head, so the sum sweeps through the
// reference's norm and dip now and then while the heading it implies is wrong.
AttachedMagnetRun runAttachedMagnet(const FusionParams& p) {
    SimImu sim;
    sim.world_from_imu = [](double t) {
        return riftlab::test::yawPitch(2.5 * std::sin(0.31 * t), 0.6 * std::sin(0.83 * t));
    };
    const Eigen::Vector3d magnet_imu(0.25, 0.1, -0.15);  // gauss, about the earth field's size (0.45)
    Fusion f(p);
    AttachedMagnetRun run;
    for (long i = 0; i <= 100000; ++i) {
        ImuSample s = sim.sample(i);
        const Eigen::Quaterniond q = sim.world_from_imu(s.t_s);
        const bool magnet = s.t_s > 20.0 && s.t_s < 80.0;
        if (magnet) {
            s.mag_imu += magnet_imu;
            if (passesNormAndDip(s.mag_imu, q, sim.field_world, p)) ++run.passing_samples;
        }
        f.update(s);
        if (s.t_s > 20.0) run.worst_heading_err_rad = std::max(run.worst_heading_err_rad, headingErrorRad(f, q));
    }
    return run;
}

}  // namespace

TEST_CASE("a magnet attached to the head that passes the norm and dip tests for moments does not pull the heading",
          "[fusion]") {
    const AttachedMagnetRun run = runAttachedMagnet(FusionParams{});
    INFO("passing samples " << run.passing_samples << ", worst heading error " << run.worst_heading_err_rad / kDegToRad
                            << " deg");
    CHECK(run.passing_samples > 500);  // the scenario does sweep through the reference field
    CHECK(run.worst_heading_err_rad < 0.5 * kDegToRad);
    // Without the hysteresis (mag_recover_time_s = 0) those moments correct yaw with a wrong heading.
    FusionParams no_hysteresis;
    no_hysteresis.mag_recover_time_s = 0.0;
    const AttachedMagnetRun bad = runAttachedMagnet(no_hysteresis);
    INFO("without hysteresis: worst heading error " << bad.worst_heading_err_rad / kDegToRad << " deg");
    CHECK(bad.worst_heading_err_rad > 2.0 * run.worst_heading_err_rad);
}

TEST_CASE("after a long disturbance the heading is found again quickly", "[fusion]") {
    // A gyro bias about the vertical while the head keeps moving (no rest to learn it): during a 40 s disturbance
    // the heading drifts by several degrees; when the field is back (after the 1.5 s hysteresis), it is re-found
    // within seconds instead of the ~30 s of alpha_2.
    const auto run = [](const FusionParams& p) {
        SimImu sim;
        sim.world_from_imu = [](double t) {
            return riftlab::test::yawPitch(1.2 * std::sin(0.5 * t), 0.2 * std::sin(0.9 * t));
        };
        sim.gyro_bias_imu = Eigen::Vector3d(0.0, 0.3, 0.0) * kDegToRad;
        Fusion f(p);
        double at_end_of_disturbance = 0.0, err_later = 0.0;
        for (long i = 0; i <= 70000; ++i) {
            ImuSample s = sim.sample(i);
            // Norm far off and never steady (so never taken as a new field): rejected throughout.
            if (s.t_s > 20.0 && s.t_s < 60.0) s.mag_imu *= 1.6 + 0.4 * std::sin(2.0 * s.t_s);
            f.update(s);
            const Eigen::Quaterniond q = sim.world_from_imu(s.t_s);
            if (i == 60000) at_end_of_disturbance = headingErrorRad(f, q);
            if (i == 70000) err_later = headingErrorRad(f, q);
        }
        return std::pair{at_end_of_disturbance, err_later};
    };
    // The bias in motion off: it would learn the bias and leave little drift to re-find (this tests the re-finding).
    FusionParams p;
    p.motion_bias_enabled = false;
    const auto [drift, after] = run(p);
    FusionParams slow = p;
    slow.mag_reconverge_samples = 0.0;  // only alpha_2 (mag_tau_s)
    const auto [drift_slow, after_slow] = run(slow);
    INFO("drift " << drift / kDegToRad << " deg, 10 s later " << after / kDegToRad
                  << " deg (without re-finding: " << after_slow / kDegToRad << " deg)");
    CHECK(drift > 3.0 * kDegToRad);
    CHECK(after < 0.3 * drift);
    CHECK(after_slow > 2.0 * after);  // alpha_2 alone is much slower
}

TEST_CASE("a field that flickers across the disturbance tests now and then is still used", "[fusion]") {
    // 50 ms of a strong disturbance once a second (a cable, a phone): each flicker used to restart the 1.5 s
    // hysteresis, so the field was never used again. With the timers leaking instead, it is used between flickers.
    SimImu sim;
    sim.world_from_imu = [](double t) {
        return riftlab::test::yawPitch(1.2 * std::sin(0.5 * t), 0.2 * std::sin(0.9 * t));
    };
    sim.gyro_bias_imu = Eigen::Vector3d(0.0, 0.3, 0.0) * kDegToRad;
    Fusion f;
    long used_late = 0, steps_late = 0;
    double worst = 0.0;
    for (long i = 0; i <= 90000; ++i) {
        ImuSample s = sim.sample(i);
        const bool flicker = s.t_s > 20.0 && std::fmod(s.t_s, 1.0) < 0.05;
        if (flicker) s.mag_imu *= 1.8;
        const long used = f.diagnostics().mag_used;
        f.update(s);
        if (s.t_s > 40.0) {
            steps_late += i % 10 == 0;
            used_late += f.diagnostics().mag_used - used;
            worst = std::max(worst, headingErrorRad(f, sim.world_from_imu(s.t_s)));
        }
    }
    INFO("mag used " << used_late << " of about " << steps_late << " yaw steps after 40 s; worst heading error "
                     << worst / kDegToRad << " deg");
    CHECK(used_late > steps_late / 2);
    CHECK(worst < 1.0 * kDegToRad);
}

TEST_CASE("after a gap while the head turns the on-line model still fits and the bias about up is learned",
          "[fusion]") {
    // The simulated DK1 (uncalibrated board field, default errors) looking around, no samples from 20 s for 2 s: the
    // heading re-found after the gap is the head's unseen turn, not a correction, so the on-line fit's readings after
    // the gap agree with those before, the applied model keeps fitting them, and the heading residual goes on
    // feeding the bias about up. (With the turn booked in the fit's frame the model stopped fitting from the gap to
    // the end of the run in every seed, and no slope was taken after it.) After an unseen turn the heading is as
    // good as the model at the new orientation (seed 1 turns 82 deg unseen, and its readings after the gap sit a
    // few degrees off those before): a window the model stops fitting within its minimum time after the gap is
    // started afresh (without that, seeds 1 and 4 never fitted again and seed 5 in 10 of the 29 checks).
    for (const std::uint64_t seed : {1, 2, 3, 4, 5}) {
        auto motion = sim::makeScenario("look_around", 60.0, seed);
        REQUIRE(motion.ok());
        sim::SimulatedImu imu(*motion, sim::ImuModelParams{}, seed);
        Fusion f;
        long fits_after = 0, checks_after = 0, slopes_after = 0;
        double last_slope = std::numeric_limits<double>::quiet_NaN();
        for (long i = 1; i <= 60000; ++i) {
            const ImuSample s = imu.next();
            if (s.t_s >= 20.0 && s.t_s < 22.0) continue;
            f.update(s);
            if (s.t_s < 32.0) continue;  // the fit's window holds 10 s of readings after the gap
            if (i % 1000 == 0) {
                ++checks_after;
                fits_after += f.state().mag_model_fits;
            }
            if (f.state().yaw_slope_rad_s != last_slope) {
                last_slope = f.state().yaw_slope_rad_s;
                ++slopes_after;
            }
        }
        INFO("seed " << seed << ": model fits in " << fits_after << " of " << checks_after
                     << " checks from 32 s; heading slopes taken " << slopes_after);
        CHECK(f.diagnostics().reconnects == 1);
        CHECK(fits_after >= checks_after / 2);
        CHECK(slopes_after >= 5);
    }
}

TEST_CASE("the on-line hard-iron fit applies again after a magnet pass", "[fusion]") {
    // The simulated DK1 (board field about 30 % of the earth's, uncalibrated) with a magnet carried past at 10 s,
    // before the first fit: a window the readings no longer fit is started afresh once the field is undisturbed, so
    // the fit applies again and the heading is found.
    int applied_late = 0;
    for (const std::uint64_t seed : {1, 2, 3}) {
        auto motion = sim::makeScenario("magnet_pass", 120.0, seed);
        REQUIRE(motion.ok());
        sim::SimulatedImu imu(*motion, sim::ImuModelParams{}, seed);
        Fusion f;
        double err_late = 0.0;
        long n_late = 0;
        for (long i = 1; i <= 120000; ++i) {
            f.update(imu.next());
            if (i > 90000) {
                err_late += angleBetween(f.worldFromImu(), imu.truth().world_from_head * kHeadFromImu);
                ++n_late;
            }
        }
        const bool usable = f.diagnostics().mag_online_usable;
        INFO("seed " << seed << ": fit usable at the end " << usable << ", residual "
                     << f.diagnostics().mag_online_residual_rel << ", mean error after 90 s "
                     << err_late / n_late / kDegToRad << " deg");
        // Seed 3's uncalibrated field stays judged disturbed, so its poisoned window is not started afresh (open).
        applied_late += usable && f.state().mag_online_applied && err_late / n_late < 5.0 * kDegToRad;
    }
    CHECK(applied_late >= 2);
}

TEST_CASE("the start-up heading is the mean of the first mag readings, not the first one", "[fusion]") {
    // Noisy magnetometer (2 deg of heading noise per reading): 1 s after the first field is accepted, the
    // heading is within a fraction of the per-reading noise, over several noise seeds.
    SimImu sim;
    const Eigen::Quaterniond truth = riftlab::test::yawPitch(0.7, -0.1);
    sim.world_from_imu = [&](double) { return truth; };
    double sum_sq = 0.0;
    const int seeds = 8;
    for (int seed = 1; seed <= seeds; ++seed) {
        std::mt19937 rng(seed);
        std::normal_distribution<double> noise(0.0, 0.447 * 2.0 * kDegToRad);  // gauss, ~2 deg of the field
        Fusion f;
        for (long i = 0; i <= 6000; ++i) {
            ImuSample s = sim.sample(i);
            s.mag_imu += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
            f.update(s);
        }
        const double e = headingErrorRad(f, truth);
        sum_sq += e * e;
    }
    const double rms = std::sqrt(sum_sq / seeds);
    INFO("heading error RMS over seeds, 1 s after start-up: " << rms / kDegToRad << " deg");
    CHECK(rms < 0.5 * kDegToRad);
}

TEST_CASE("the heading starts from the magnetometer; without it, it is arbitrary but steady", "[fusion]") {
    SimImu sim;
    const Eigen::Quaterniond truth = riftlab::test::yawPitch(2.0, 0.1);
    sim.world_from_imu = [&](double) { return truth; };
    Fusion f;
    for (long i = 0; i <= 8000; ++i) f.update(sim.sample(i));
    CHECK_THAT(f.worldFromImu(), IsNearRotation(truth, 0.5 * kDegToRad));
    CHECK(f.diagnostics().mag_fields_accepted == 1);
    // Without the magnetometer the heading is the first sample's (the minimal rotation that levels it, here far
    // from the true 2 rad) and stays there: level, and not turning.
    FusionParams off;
    off.mag_enabled = false;
    Fusion g(off);
    g.update(sim.sample(0));
    const Eigen::Quaterniond first = g.worldFromImu();
    for (long i = 1; i <= 8000; ++i) g.update(sim.sample(i));
    CHECK(tiltErrorRad(g, truth) < 0.05 * kDegToRad);
    CHECK(std::abs(riftlab::test::yawOf(g.worldFromImu() * truth.conjugate())) > 60.0 * kDegToRad);
    CHECK(angleBetween(g.worldFromImu(), first) < 0.05 * kDegToRad);
    CHECK(g.diagnostics().mag_used == 0);
}

TEST_CASE("mag logic is scale-invariant: uT and gauss give the same estimate", "[fusion]") {
    SimImu gauss;
    gauss.world_from_imu = [](double t) {
        return riftlab::test::yawPitch(1.0 * std::sin(0.5 * t), 0.3 * std::sin(0.8 * t));
    };
    SimImu ut = gauss;
    ut.field_world *= kGaussToMicrotesla;
    Fusion a;
    Fusion b;
    for (long i = 0; i <= 20000; ++i) {
        a.update(gauss.sample(i));
        b.update(ut.sample(i));
    }
    CHECK_THAT(a.worldFromImu(), IsNearRotation(b.worldFromImu(), 1e-6));
}

TEST_CASE("recenterYaw zeroes the heading, keeps the tilt, and the mag keeps the new heading", "[fusion]") {
    SimImu sim;
    const Eigen::Quaterniond truth = riftlab::test::yawPitch(1.0, 0.3);
    sim.world_from_imu = [&](double) { return truth; };
    Fusion f;
    long i = 0;
    for (; i <= 10000; ++i) f.update(sim.sample(i));
    const double tilt_before = tiltErrorRad(f, truth);
    f.recenterYaw();
    CHECK(std::abs(riftlab::test::yawOf(f.worldFromImu())) < 1e-9);
    CHECK(tiltErrorRad(f, truth) == Approx(tilt_before).margin(1e-9));
    for (; i <= 70000; ++i) f.update(sim.sample(i));
    CHECK(std::abs(riftlab::test::yawOf(f.worldFromImu())) < 0.2 * kDegToRad);
}

TEST_CASE("bad samples are counted and skipped, never integrated", "[fusion]") {
    Fusion f(gyroOnly());
    ImuSample s;
    s.accel_imu = Eigen::Vector3d(0, kStandardGravity, 0);
    s.gyro_imu = Eigen::Vector3d(0.1, 0, 0);
    f.update(s);
    const Eigen::Quaterniond q0 = f.worldFromImu();
    ImuSample bad = s;
    bad.t_s = 0.001;
    bad.gyro_imu.x() = std::nan("");
    f.update(bad);
    bad = s;
    bad.t_s = std::numeric_limits<double>::infinity();
    f.update(bad);
    bad = s;
    bad.t_s = -1.0;  // backwards
    f.update(bad);
    bad = s;
    bad.t_s = 0.001;
    bad.accel_imu.y() = std::nan("");
    f.update(bad);
    CHECK(f.diagnostics().rejected_samples == 4);
    CHECK(f.worldFromImu().coeffs() == q0.coeffs());
    // A NaN magnetometer only skips the yaw step.
    Fusion g;
    ImuSample m = s;
    m.mag_imu = Eigen::Vector3d(std::nan(""), 0, 0);
    g.update(m);
    m.t_s = 0.001;
    g.update(m);
    CHECK(g.diagnostics().rejected_samples == 0);
    CHECK(g.diagnostics().mag_absent >= 1);
    CHECK(isFinite(g.worldFromImu()));
}

TEST_CASE("a time gap is a reconnect: nothing integrated over it, counted", "[fusion]") {
    Fusion f(gyroOnly());
    ImuSample s;
    s.gyro_imu = Eigen::Vector3d(0, 1.0, 0);
    f.update(s);
    s.t_s = 10.0;
    f.update(s);
    CHECK(f.diagnostics().time_gaps == 1);
    CHECK(f.diagnostics().reconnects == 1);
    CHECK(f.diagnostics().reacquiring);
    CHECK(f.diagnostics().dt_s == 0.0);
    CHECK(angleBetween(f.worldFromImu(), Eigen::Quaterniond::Identity()) < 1e-12);
}

TEST_CASE("after a 2 s gap while the head turns the orientation is found again from gravity and the field",
          "[fusion]") {
    SimImu sim;
    sim.world_from_imu = [](double t) {
        return riftlab::test::yawPitch(1.5 * std::sin(0.6 * t), 0.3 * std::sin(0.9 * t));
    };
    Fusion f;
    double err_after = 0.0;
    for (long i = 0; i <= 40000; ++i) {
        const ImuSample s = sim.sample(i);
        if (s.t_s >= 20.0 && s.t_s < 22.0) continue;  // unplugged
        f.update(s);
        if (s.t_s >= 25.0) err_after = std::max(err_after, angleBetween(f.worldFromImu(), sim.world_from_imu(s.t_s)));
    }
    INFO("worst error from 3 s after the gap " << err_after / kDegToRad << " deg");
    CHECK(f.diagnostics().reconnects == 1);
    CHECK(err_after < 1.0 * kDegToRad);
}

TEST_CASE("a slow pan is not taken for rest and not learned as bias", "[fusion]") {
    // Ideal sensors: still for 3 s, a 1.5 deg/s yaw pan for 10 s (15 deg), still again. The gyro is steady through
    // the pan, so only the field's direction tells the pan from a bias.
    SimImu sim;
    const auto yaw = [](double t) { return t < 3.0 ? 0.0 : (std::min(t, 13.0) - 3.0) * 1.5 * kDegToRad; };
    sim.world_from_imu = [&](double t) { return riftlab::test::yawPitch(0.4 + yaw(t), 0.1); };
    for (const bool mag : {true, false}) {
        FusionParams p;
        p.mag_enabled = mag;
        Fusion f(p);
        f.update(sim.sample(0));
        const Eigen::Quaterniond start = f.worldFromImu();
        double worst_bias = 0.0;
        bool rest_in_pan = false;
        for (long i = 1; i <= 20000; ++i) {
            const ImuSample s = sim.sample(i);
            f.update(s);
            worst_bias = std::max(worst_bias, f.state().gyro_bias_imu.norm());
            if (s.t_s > 4.0 && s.t_s < 13.0 && f.diagnostics().at_rest) rest_in_pan = true;
        }
        // Without the magnetometer: the turn the estimate shows between start and end, against the true 15 deg; with
        // it the heading is absolute (north found after the start), so its error against the truth.
        const double turned = riftlab::test::yawOf(f.worldFromImu() * start.conjugate());
        const double heading_err = headingErrorRad(f, sim.world_from_imu(20.0));
        INFO("mag " << mag << ": turned " << turned / kDegToRad << " deg, heading error " << heading_err / kDegToRad
                    << " deg, largest bias " << worst_bias / kDegToRad << " deg/s, rest in the pan " << rest_in_pan);
        CHECK(!rest_in_pan);
        CHECK(worst_bias < 0.05 * kDegToRad);
        if (mag) {
            CHECK(heading_err < 0.5 * kDegToRad);
        } else {
            CHECK(std::abs(turned - 15.0 * kDegToRad) < 0.5 * kDegToRad);
        }
    }
}

TEST_CASE("a sudden heading error is corrected without moving the bias", "[fusion]") {
    SimImu sim;
    sim.world_from_imu = [](double t) {
        return riftlab::test::yawPitch(1.2 * std::sin(0.5 * t), 0.2 * std::sin(0.9 * t));
    };
    Fusion f;
    for (long i = 0; i <= 60000; ++i) f.update(sim.sample(i));
    const Eigen::Vector3d bias_before = f.state().gyro_bias_imu;
    FusionState st = f.state();
    st.world_from_imu = quatFromAxisAngle(kUpWorld, 20.0 * kDegToRad) * st.world_from_imu;  // a 20 deg heading error
    f.setState(st);
    double worst_shift = 0.0;
    for (long i = 60001; i <= 120000; ++i) {
        f.update(sim.sample(i));
        worst_shift = std::max(worst_shift, (f.state().gyro_bias_imu - bias_before).norm());
    }
    INFO("largest bias change " << worst_shift / kDegToRad << " deg/s");
    CHECK(worst_shift < 0.02 * kDegToRad);
    CHECK(headingErrorRad(f, sim.world_from_imu(120.0)) < 2.0 * kDegToRad);  // 60 s = 2 mag_tau_s: e^-2 of 20 deg
}

TEST_CASE("eq. (4) gyro calibration is applied before integration", "[fusion]") {
    FusionParams p = gyroOnly();
    Eigen::Matrix3d k;
    k << 1.02, 0.01, 0.0, -0.005, 0.98, 0.0, 0.0, 0.003, 1.01;
    p.gyro_calibration.scale = k;
    p.gyro_calibration.bias_table = {{30.0, Eigen::Vector3d(0.02, 0, 0)}, {20.0, Eigen::Vector3d(0, 0.01, 0)}};
    Fusion f(p);
    const Eigen::Vector3d omega(0.2, -0.1, 0.3);
    ImuSample s;
    s.temperature_c = 27.5;  // bias = 0.25 * b(20) + 0.75 * b(30)
    s.gyro_imu = k * omega + Eigen::Vector3d(0.015, 0.0025, 0);
    f.update(s);
    s.t_s = 0.01;
    f.update(s);
    CHECK(f.angularVelocityImu().isApprox(omega, 1e-12));
}

// A simulated DK1 at 1 kHz (the paper's fast back-and-forth, sensor errors on, mag at 220 Hz held in between): the
// 9D estimate equals the one recorded with issue 26's filter (bias in motion, the first north as the frame, the
// start-up gate at most mag_startup_slow_max_s) to 1e-12 at every checkpoint. Regenerate the figures only for an
// intended change of the filter (or of the simulator).
TEST_CASE("simulated-head estimate equals the recorded one to 1e-12", "[fusion]") {
    struct Checkpoint {
        long sample;
        double q[4];  // w, x, y, z
    };
    const std::vector<Checkpoint> expected = {
        {3000, {0.92060913644903153, 0.033403453798004121, -0.38895071276573673, 0.0089649428307357008}},
        {6000, {0.86497600301135646, 0.029847978378078704, 0.50056546229144683, -0.018969195085454058}},
        {9000, {0.93066355432695058, 0.021908813249621909, -0.36520791755686105, 0.0029205313389037953}},
        {12000, {0.99210160733089681, 0.015204386202008707, -0.12446251052801306, -0.0035086813385041913}},
        {15000, {0.95997827320236995, 0.021998874044182694, -0.27920379911206888, 0.0017329401523657223}},
        {18000, {0.8785309174170205, -0.018240754505633682, 0.47725525766549898, 0.0088386112094422965}},
        {21000, {0.88807679834460862, 0.011927223950424328, 0.45948225357738098, -0.0073075452976639772}},
        {24000, {0.89026552890139277, 0.029984671183852458, 0.45411452687363968, -0.017555740549738397}},
        {27000, {0.91495641913309145, 0.0002753888133830089, -0.40353594028290518, -0.0036633520366080121}},
        {30000, {0.88768493901982048, -0.018322989339524604, -0.45989233553845482, -0.013369996710030979}},
    };
    auto motion = sim::makeScenario("fast_back_and_forth", 30.0, 7);
    REQUIRE(motion.ok());
    sim::SimulatedImu imu(*motion, sim::ImuModelParams{}, 11);
    Fusion f;
    std::size_t next = 0;
    double worst = 0.0;
    for (long i = 1; i <= 30000; ++i) {
        f.update(imu.next());
        if (next < expected.size() && i == expected[next].sample) {
            const Eigen::Quaterniond q = f.worldFromImu();
            const Eigen::Vector4d e(expected[next].q[1], expected[next].q[2], expected[next].q[3], expected[next].q[0]);
            worst = std::max(worst,
                             std::min((q.coeffs() - e).cwiseAbs().maxCoeff(), (q.coeffs() + e).cwiseAbs().maxCoeff()));
            ++next;
        }
    }
    INFO("largest difference " << worst);
    CHECK(next == expected.size());
    CHECK(worst <= 1e-12);
}

TEST_CASE("a head that is never slow from the start still gets its heading from the magnetometer", "[fusion]") {
    // Turning at 29 deg/s about up from the first sample (above mag_new_min_gyro_rad_s throughout) with 0.5 deg/s of
    // gyro bias about up: the start-up gate waits for slow readings only mag_startup_slow_max_s, then every reading
    // counts. Without that limit (the gate kept for an hour) no reading is ever used and the heading drifts freely.
    const auto headingErrorDeg = [](double slow_max_s) {
        SimImu sim;
        sim.world_from_imu = [](double t) { return yawPitch(0.5 * t, 0.2 * std::sin(0.7 * t)); };
        sim.gyro_bias_imu = Eigen::Vector3d(0.0, 0.5 * kDegToRad, 0.0);
        FusionParams p;
        p.mag_startup_slow_max_s = slow_max_s;
        Fusion f(p);
        double worst_late = 0.0;
        for (long i = 0; i <= 60000; ++i) {
            f.update(sim.sample(i));
            if (i >= 40000) {
                const Eigen::Quaterniond e = f.worldFromImu() * sim.world_from_imu(i * 1e-3).conjugate();
                worst_late = std::max(worst_late, std::abs(yawOf(canonical(e))) * kRadToDeg);
            }
        }
        return worst_late;
    };
    const double limited = headingErrorDeg(FusionParams{}.mag_startup_slow_max_s);
    const double unlimited = headingErrorDeg(3600.0);
    INFO("worst heading error 40-60 s: " << limited << " deg with the limit, " << unlimited << " deg without");
    CHECK(limited < 2.0);
    CHECK(unlimited > 10.0);  // the case the limit is for
}

TEST_CASE("update returns what it did with each sample", "[fusion]") {
    ImuSample s;
    s.accel_imu = Eigen::Vector3d(0, kStandardGravity, 0);
    const auto at = [&s](double t) {
        ImuSample o = s;
        o.t_s = t;
        return o;
    };
    Fusion f;
    const FusionDiagnostics& d = f.diagnostics();
    SECTION("first, used, gap reset") {
        CHECK(f.update(at(0.0)) == SampleStatus::kFirst);
        CHECK(f.update(at(0.001)) == SampleStatus::kUsed);
        CHECK(f.update(at(0.001 + 2.0 * f.params().max_dt_s)) == SampleStatus::kGapReset);
        CHECK(f.diagnostics().time_gaps == 1);
        CHECK(f.update(at(0.202)) == SampleStatus::kUsed);
        CHECK(d.samples == 4);
        CHECK(d.rejected_samples == 0);
        for (SampleStatus st : {SampleStatus::kUsed, SampleStatus::kFirst, SampleStatus::kGapReset}) {
            CHECK(sampleUsed(st));
        }
    }
    SECTION("non-finite time, gyro or accel") {
        CHECK(f.update(at(std::nan(""))) == SampleStatus::kNonFinite);  // before the first sample too
        CHECK(f.update(at(0.0)) == SampleStatus::kFirst);
        ImuSample bad = at(0.001);
        bad.gyro_imu.x() = std::numeric_limits<double>::infinity();
        CHECK(f.update(bad) == SampleStatus::kNonFinite);
        bad = at(0.001);
        bad.accel_imu.z() = std::nan("");
        CHECK(f.update(bad) == SampleStatus::kNonFinite);
        CHECK(d.rejected_samples == 3);
        CHECK(d.implausible_samples == 0);
        CHECK(d.samples == 1);
    }
    SECTION("time going back and duplicate time") {
        CHECK(f.update(at(0.0)) == SampleStatus::kFirst);
        CHECK(f.update(at(0.002)) == SampleStatus::kUsed);
        const Eigen::Quaterniond q = f.worldFromImu();
        CHECK(f.update(at(0.001)) == SampleStatus::kTimeBackwards);
        CHECK(f.update(at(0.002)) == SampleStatus::kDuplicateTime);
        CHECK(f.worldFromImu().coeffs() == q.coeffs());
        CHECK(f.timeS() == 0.002);
        CHECK(d.rejected_samples == 2);
        CHECK(d.samples == 2);
    }
    SECTION("finite but beyond the physical limits") {
        CHECK(f.update(at(0.0)) == SampleStatus::kFirst);
        ImuSample fast = at(0.001);
        fast.gyro_imu.y() = 2.0 * kMaxGyroRadS;
        CHECK(f.update(fast) == SampleStatus::kImplausible);
        ImuSample hard = at(0.001);
        hard.accel_imu.x() = 2.0 * kMaxAccelM_S2;
        CHECK(f.update(hard) == SampleStatus::kImplausible);
        CHECK(d.implausible_samples == 2);
        CHECK(d.rejected_samples == 2);
    }
    for (SampleStatus st : {SampleStatus::kNonFinite, SampleStatus::kTimeBackwards, SampleStatus::kDuplicateTime,
                            SampleStatus::kImplausible}) {
        CHECK_FALSE(sampleUsed(st));
        CHECK(std::string(describe(st)).rfind("skipped", 0) == 0);
    }
}

TEST_CASE("HorizontalAxisRotation turns vectors as Eigen's AngleAxis does, to 1e-12", "[fusion][math]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst = 0.0;
    for (int i = 0; i < 2000; ++i) {
        const double heading = kPi * u(rng);
        const Eigen::Vector3d axis(std::cos(heading), 0.0, std::sin(heading));  // horizontal, unit
        // Small corrections mostly (the tilt step), and any angle up to pi.
        const double angle = i % 2 == 0 ? 1e-3 * u(rng) : kPi * u(rng);
        const Eigen::Vector3d v = 10.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        const Eigen::Vector3d expected = Eigen::AngleAxisd(angle, axis) * v;
        const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, axis));
        const Eigen::Vector3d unit = HorizontalAxisRotation::fromQuaternion(q.w(), q.x(), q.z()) * v;
        // The same rotation from a quaternion of another norm, with k = 2 / |q|^2.
        const double scale = 0.1 + 10.0 * std::abs(u(rng));
        const double w = scale * q.w(), x = scale * q.x(), z = scale * q.z();
        const Eigen::Vector3d scaled =
            HorizontalAxisRotation::fromQuaternion(w, x, z, 2.0 / (w * w + x * x + z * z)) * v;
        worst = std::max({worst, (unit - expected).norm() / v.norm(), (scaled - expected).norm() / v.norm()});
    }
    INFO("largest relative difference " << worst);
    CHECK(worst <= 1e-12);
    // No rotation: the identity, exactly.
    const Eigen::Vector3d v(0.3, -9.8, 1.2);
    CHECK((HorizontalAxisRotation::fromQuaternion(1.0, 0.0, 0.0) * v - v).norm() == 0.0);
    CHECK((HorizontalAxisRotation{} * v - v).norm() == 0.0);
}
