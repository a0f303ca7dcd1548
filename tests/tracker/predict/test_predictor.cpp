#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/matchers.hpp"
#include "tracker/math.hpp"
#include "tracker/predict/predictor.hpp"
#include "tracker/units.hpp"

using namespace riftlab;
using namespace riftlab::tracker;
using riftlab::test::IsNearRotation;

namespace {

// Integrates q' = q * (0, omega(s) / 2) numerically (many small exact steps at the midpoint rate).
template <typename F>
Eigen::Quaterniond integrate(const Eigen::Quaterniond& q0, F omega, double t0, double t1, int steps = 20000) {
    Eigen::Quaterniond q = q0;
    const double dt = (t1 - t0) / steps;
    for (int i = 0; i < steps; ++i) q = q * quatFromRotationVector(omega(t0 + (i + 0.5) * dt) * dt);
    return q.normalized();
}

PredictionParams paramsFor(PredictorKind kind) {
    PredictionParams p;
    p.kind = kind;
    p.shorten_horizon = false;
    return p;
}

const Eigen::Quaterniond kStart(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));

}  // namespace

TEST_CASE("predictor names round-trip", "[predict]") {
    for (PredictorKind k : {PredictorKind::kNone, PredictorKind::kConstantVelocity,
                            PredictorKind::kConstantAcceleration, PredictorKind::kAdaptive}) {
        CHECK(predictorFromName(predictorName(k)) == k);
    }
    CHECK_FALSE(predictorFromName("kalman").has_value());
}

TEST_CASE("the Magnus term has the right sign", "[predict]") {
    const Eigen::Vector3d w(2.0, -1.0, 0.5), a(-10.0, 20.0, 15.0);
    const double h = 0.1;
    const Eigen::Quaterniond exact = integrate(
        kStart, [&](double s) -> Eigen::Vector3d { return w + a * s; }, 0, h);
    const Eigen::Quaterniond third = kStart * quatFromRotationVector(constantAccelerationRotation(w, a, h));
    const Eigen::Quaterniond second = kStart * quatFromRotationVector(w * h + a * (0.5 * h * h));
    const double e3 = angleBetween(exact, third), e2 = angleBetween(exact, second);
    CHECK(e3 < 0.1 * e2);  // the commutator term removes most of the error
    CHECK(e3 < 2e-3);
}

TEST_CASE("every predictor is exact on a constant rate", "[predict]") {
    const Eigen::Vector3d w(0.5, 2.0, -1.0);  // 131 deg/s
    for (PredictorKind k :
         {PredictorKind::kConstantVelocity, PredictorKind::kConstantAcceleration, PredictorKind::kAdaptive}) {
        Predictor p(paramsFor(k));
        for (int i = 1; i <= 200; ++i) p.addSample(i * 1e-3, w);
        for (double h : {0.02, 0.04, 0.1}) {
            const Eigen::Quaterniond expected = kStart * quatFromRotationVector(w * h);
            INFO(predictorName(k) << " horizon " << h);
            CHECK_THAT(p.predict(kStart, h), IsNearRotation(expected, 1e-9));
        }
    }
    Predictor none(paramsFor(PredictorKind::kNone));
    for (int i = 1; i <= 10; ++i) none.addSample(i * 1e-3, w);
    CHECK_THAT(none.predict(kStart, 0.05), IsNearRotation(kStart, 0.0));
}

TEST_CASE("constant acceleration: method 3 is exact, method 2 lags by alpha h^2 / 2", "[predict]") {
    const Eigen::Vector3d w0(0.0, 1.0, 0.0), a(0.0, 8.0, 0.0);  // one axis: no commutator
    auto omega = [&](double t) -> Eigen::Vector3d { return w0 + a * t; };
    Predictor p3(paramsFor(PredictorKind::kConstantAcceleration));
    Predictor p2(paramsFor(PredictorKind::kConstantVelocity));
    const double t_now = 0.2;
    for (int i = 1; i <= 200; ++i) {
        p3.addSample(i * 1e-3, omega(i * 1e-3));
        p2.addSample(i * 1e-3, omega(i * 1e-3));
    }
    CHECK((p3.alphaHead() - a).norm() < 1e-9);
    const double h = 0.04;
    const Eigen::Quaterniond truth = kStart * quatFromRotationVector(omega(t_now) * h + a * (0.5 * h * h));
    CHECK_THAT(p3.predict(kStart, h), IsNearRotation(truth, 1e-9));
    const double lag = angleBetween(p2.predict(kStart, h), truth);
    CHECK(lag == Approx(0.5 * a.norm() * h * h).epsilon(1e-6));
    // accel_scale 0.5 halves the acceleration term.
    PredictionParams half = paramsFor(PredictorKind::kConstantAcceleration);
    half.accel_scale = 0.5;
    Predictor ph(half);
    for (int i = 1; i <= 200; ++i) ph.addSample(i * 1e-3, omega(i * 1e-3));
    CHECK(angleBetween(ph.predict(kStart, h), truth) == Approx(0.25 * a.norm() * h * h).epsilon(1e-6));
}

TEST_CASE("horizon shortening is smooth and monotone", "[predict]") {
    CHECK(horizonFraction(0.0, 0.3, 0.0) == 0.0);
    CHECK(horizonFraction(0.3, 0.3, 0.0) == 1.0);
    CHECK(horizonFraction(1.0, 0.3, 0.0) == 1.0);
    CHECK(horizonFraction(0.0, 0.3, 0.25) == 0.25);
    CHECK(horizonFraction(0.15, 0.3, 0.0) == Approx(0.5));
    double prev = -1.0;
    for (int i = 0; i <= 100; ++i) {
        const double f = horizonFraction(0.004 * i, 0.3, 0.0);
        CHECK(f >= prev);
        // No kink: the slope is continuous, and zero at both ends of the ramp (smoothstep).
        prev = f;
    }
    const double e = 1e-6;
    CHECK((horizonFraction(0.3 - e, 0.3, 0.0) - horizonFraction(0.3 - 2 * e, 0.3, 0.0)) / e == Approx(0).margin(1e-4));
    CHECK((horizonFraction(2 * e, 0.3, 0.0) - horizonFraction(e, 0.3, 0.0)) / e == Approx(0).margin(1e-4));

    PredictionParams p = paramsFor(PredictorKind::kConstantVelocity);
    p.shorten_horizon = true;
    Predictor slow(p);
    for (int i = 1; i <= 10; ++i) slow.addSample(i * 1e-3, Eigen::Vector3d(0, 0.15, 0));
    CHECK(slow.horizonUsedS(0.04) == Approx(0.02));
    CHECK(slow.horizonUsedS(1.0) == Approx(0.5 * p.max_horizon_s));
    CHECK(slow.horizonUsedS(-0.01) == 0.0);
}

TEST_CASE("the adaptive predictor's schedule: none up to the still speed, the full horizon from the jitter speed",
          "[predict]") {
    const AdaptivePredictorParams d;
    REQUIRE(d.still_speed_rad_s < d.jitter_speed_rad_s);
    const auto used = [](double speed, const AdaptivePredictorParams& ap) {
        PredictionParams p = paramsFor(PredictorKind::kAdaptive);
        p.adaptive = ap;
        Predictor pr(p);
        for (int i = 1; i <= 40; ++i) pr.addSample(i * 1e-3, Eigen::Vector3d(0, speed, 0));
        return pr.horizonUsedS(0.04);
    };
    CHECK(used(0.0, d) == 0.0);
    CHECK(used(0.5 * d.still_speed_rad_s, d) == 0.0);
    CHECK(used(d.still_speed_rad_s, d) == 0.0);
    CHECK(used(0.5 * (d.still_speed_rad_s + d.jitter_speed_rad_s), d) == Approx(0.02));  // half way: smoothstep 0.5
    CHECK(used(d.jitter_speed_rad_s, d) == Approx(0.04));
    CHECK(used(2.0, d) == Approx(0.04));
    double prev = -1.0;
    for (int i = 0; i <= 50; ++i) {
        const double h = used(0.004 * i, d);
        CHECK(h >= prev);
        prev = h;
    }
    AdaptivePredictorParams off = d;
    off.jitter_speed_rad_s = 0.0;  // no schedule: the full horizon at every speed
    CHECK(used(0.01, off) == Approx(0.04));
    // A still speed at or above the full speed is refused (the old parameters stay).
    PredictionParams bad = paramsFor(PredictorKind::kAdaptive);
    bad.adaptive.still_speed_rad_s = bad.adaptive.jitter_speed_rad_s;
    Predictor pr(paramsFor(PredictorKind::kAdaptive));
    CHECK_FALSE(pr.setParams(bad));
    CHECK(pr.params().adaptive.still_speed_rad_s == d.still_speed_rad_s);
    bad.adaptive.still_speed_rad_s = -0.01;
    CHECK_FALSE(pr.setParams(bad));
}

namespace {

// A head turn that reverses about one axis: +5 rad/s, then omega = 5 cos(pi (t - t0) / T) over T = 0.1 s, then
// -5 rad/s (peak acceleration 157 rad/s^2 and jerk 4935 rad/s^3, inside the head limits of AdaptivePredictorParams).
// The angle of the reversal's rotation from time 0 to t (closed form of the integral of reversalOmega), rad.
double reversalAngle(double t) {
    constexpr double t0 = 0.5, T = 0.1;
    if (t <= t0) return 5.0 * t;
    if (t <= t0 + T) return 5.0 * t0 + 5.0 * T / kPi * std::sin(kPi * (t - t0) / T);
    return 5.0 * t0 - 5.0 * (t - t0 - T);
}

}  // namespace

TEST_CASE("the adaptive predictor does not overshoot a head reversal", "[predict]") {
    // Through the reversal the true angle peaks at 5 t0 + 5 T / pi. Before the head starts to slow down no causal
    // predictor can know it will, so even constant velocity passes that turning point: at u = pi (t - t0) / T it
    // predicts 5 cos(u) h while the head turns only 5 T / pi (1 - sin u) more, an overshoot that is largest at
    // tan u = T / (pi h): 5 (sqrt(h^2 + (T / pi)^2) - T / pi) = 0.180 rad (10.3 deg) at 60 ms. The adaptive
    // predictor's alpha and jerk terms see the slowing down, so it may pass the turning point by no more than that
    // (it does by 0.151 rad; without its alpha and jerk terms by 0.182, with the alpha term's sign flipped by 0.331),
    // nor by more than the constant-velocity predictor run beside it; and over the reversal the worst error of (4)
    // must be below that of no prediction and of constant velocity.
    const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 1.0, 0.1).normalized();
    Predictor adaptive(paramsFor(PredictorKind::kAdaptive));
    Predictor velocity(paramsFor(PredictorKind::kConstantVelocity));
    const double h = 0.06, dt = 1e-3;
    const double peak = reversalAngle(0.55);
    double worst_adaptive = 0, worst_velocity = 0, worst_none = 0, over_adaptive = 0, over_velocity = 0;
    for (int i = 1; i <= 800; ++i) {
        const double t = i * dt;
        // The gyro sample is the mean rate over its interval, as in the simulator.
        const Eigen::Vector3d w = axis * ((reversalAngle(t) - reversalAngle(t - dt)) / dt);
        for (Predictor* p : {&adaptive, &velocity}) p->addSample(t, w);
        if (t < 0.40 || t > 0.70) continue;  // the reversal and 0.1 s either side
        const double truth = reversalAngle(t + h) - reversalAngle(t);
        const Eigen::Vector3d r = adaptive.predictedRotation(h);
        worst_adaptive = std::max(worst_adaptive, (r - axis * truth).norm());
        worst_velocity = std::max(worst_velocity, (velocity.predictedRotation(h) - axis * truth).norm());
        worst_none = std::max(worst_none, std::abs(truth));
        over_adaptive = std::max(over_adaptive, reversalAngle(t) + r.dot(axis) - peak);
        over_velocity = std::max(over_velocity, reversalAngle(t) + velocity.predictedRotation(h).dot(axis) - peak);
    }
    INFO("worst error over the reversal at 60 ms: adaptive "
         << worst_adaptive << " constant velocity " << worst_velocity << " none " << worst_none
         << " rad; overshoot adaptive " << over_adaptive << " velocity " << over_velocity << " rad");
    constexpr double T = 0.1;  // the reversal's length (reversalAngle)
    const double constant_velocity_overshoot = 5.0 * (std::sqrt(h * h + (T / kPi) * (T / kPi)) - T / kPi);
    CHECK(over_velocity == Approx(constant_velocity_overshoot).margin(0.005));  // the test measures what it says
    CHECK(over_adaptive <= constant_velocity_overshoot);
    CHECK(over_adaptive - over_velocity < 0.01);  // 0.6 deg
    CHECK(worst_adaptive < worst_none);
    CHECK(worst_adaptive < worst_velocity);
}

TEST_CASE("the adaptive predictor's extrapolation is bounded by the head limits", "[predict]") {
    // A step of 100 rad/s in one sample (impossible for a head; a glitch): with the window check off, the alpha +
    // jerk part stays within max_accel h^2 / 2, and the whole rotation within max(|omega|, max_speed) h.
    PredictionParams p = paramsFor(PredictorKind::kAdaptive);
    p.adaptive.secant_factor = 1e9;
    p.adaptive.feedback_tau_s = 0.0;  // gains 1: the bound is the extrapolation's own
    p.adaptive.jitter_speed_rad_s = 0.0;
    Predictor pr(p);
    for (int i = 1; i <= 100; ++i) pr.addSample(i * 1e-3, Eigen::Vector3d(0, i < 100 ? 0.5 : 100.0, 0));
    for (double h : {0.02, 0.06, 0.1}) {
        const Eigen::Vector3d r = pr.predictedRotation(h);
        INFO("h " << h << " rotation " << r.transpose());
        CHECK((r - pr.omegaHead() * h).norm() <= 0.5 * p.adaptive.max_accel_rad_s2 * h * h * (1 + 1e-9));
        CHECK(r.norm() <= 100.0 * h * (1 + 1e-9));
    }
    CHECK(pr.alphaHead().norm() <= p.adaptive.max_accel_rad_s2 * (1 + 1e-12));
    // With the window check (default): a step gives at most secant_factor times its own mean acceleration.
    Predictor d(paramsFor(PredictorKind::kAdaptive));
    for (int i = 1; i <= 100; ++i) d.addSample(i * 1e-3, Eigen::Vector3d(0, i < 100 ? 0.5 : 1.5, 0));
    const double h = 0.06;
    const double secant = 1.0 / 0.020;  // 1 rad/s over the 20 ms window
    CHECK((d.predictedRotation(h) - d.omegaHead() * h).norm() <= AdaptivePredictorParams{}.feedback_max_gain * 0.5 *
                                                                     AdaptivePredictorParams{}.secant_factor * secant *
                                                                     h * h * (1 + 1e-9));
}

TEST_CASE("the adaptive predictor's error feedback turns prediction down where it does not help", "[predict]") {
    // A 12 Hz oscillation (a vibration, not a head turn) predicted 40 ms ahead, about half its period: extrapolating
    // the rate predicts the wrong way. The feedback must learn that and predict less (towards no prediction).
    auto angle = [](double t) { return 2.0 / (2 * kPi * 12) * (1 - std::cos(2 * kPi * 12 * t)); };
    PredictionParams pa = paramsFor(PredictorKind::kAdaptive);
    pa.adaptive.jitter_speed_rad_s = 0.0;
    PredictionParams off = pa;
    off.adaptive.feedback_tau_s = 0.0;
    Predictor fb(pa), nofb(off);
    const double h = 0.04, dt = 1e-3;
    double e_fb = 0, e_off = 0, e_none = 0;
    for (int i = 1; i <= 2000; ++i) {
        const double t = i * dt;
        const Eigen::Vector3d w = Eigen::Vector3d(0, (angle(t) - angle(t - dt)) / dt, 0);
        fb.addSample(t, w);
        nofb.addSample(t, w);
        if (t < 1.0) continue;
        const double truth = angle(t + h) - angle(t);
        e_fb += std::abs(fb.predictedRotation(h).y() - truth);
        e_off += std::abs(nofb.predictedRotation(h).y() - truth);
        e_none += std::abs(truth);
    }
    INFO("mean error: feedback " << e_fb / 1000 << " no feedback " << e_off / 1000 << " none " << e_none / 1000);
    CHECK(e_fb < 0.5 * e_off);
    CHECK(e_fb < e_none);
    CHECK(fb.feedbackGains(h).first < 0.5);  // the velocity part is turned down
    CHECK(nofb.feedbackGains(h).first == 1.0);
}

TEST_CASE("invalid settings are refused and leave the predictor usable", "[predict]") {
    Predictor p;
    PredictionParams bad;
    bad.velocity_window = 2;
    bad.velocity_order = 2;
    CHECK_FALSE(p.setParams(bad).ok());
    bad = PredictionParams{};
    bad.accel_window = Predictor::kMaxWindow + 1;
    CHECK_FALSE(p.setParams(bad).ok());
    CHECK(p.params().velocity_window == PredictionParams{}.velocity_window);
    p.addSample(0.001, Eigen::Vector3d(std::nan(""), 0, 0));
    p.addSample(0.001, Eigen::Vector3d(1, 0, 0));
    p.addSample(0.001, Eigen::Vector3d(1, 0, 0));
    CHECK(p.diagnostics().rejected_samples == 2);
    CHECK(p.predict(Eigen::Quaterniond::Identity(), 0.02).coeffs().allFinite());
}
