#include <catch2/catch.hpp>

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
    const Eigen::Quaterniond exact = integrate(kStart, [&](double s) -> Eigen::Vector3d { return w + a * s; }, 0, h);
    const Eigen::Quaterniond third = kStart * quatFromRotationVector(constantAccelerationRotation(w, a, h));
    const Eigen::Quaterniond second = kStart * quatFromRotationVector(w * h + a * (0.5 * h * h));
    const double e3 = angleBetween(exact, third), e2 = angleBetween(exact, second);
    CHECK(e3 < 0.1 * e2);  // the commutator term removes most of the error
    CHECK(e3 < 2e-3);
}

TEST_CASE("every predictor is exact on a constant rate", "[predict]") {
    const Eigen::Vector3d w(0.5, 2.0, -1.0);  // 131 deg/s
    for (PredictorKind k : {PredictorKind::kConstantVelocity, PredictorKind::kConstantAcceleration,
                            PredictorKind::kAdaptive}) {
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

TEST_CASE("the adaptive predictor does not extrapolate through a stop", "[predict]") {
    // Decelerating to rest at t = 0.25 s: omega = 2 (0.25 - t) rad/s. Constant acceleration predicts a reversal;
    // the adaptive predictor stops at zero.
    auto omega = [](double t) -> Eigen::Vector3d { return Eigen::Vector3d(0, 8.0 * (0.25 - t), 0); };
    PredictionParams pa = paramsFor(PredictorKind::kAdaptive);
    pa.adaptive.accel_decay_s = 0.0;
    pa.adaptive.accel_gain = 1.0;
    pa.adaptive.stop_at_reversal = true;
    pa.adaptive.jitter_speed_rad_s = 0.0;  // no shortening: this test is about the stop
    pa.adaptive.feedback_horizon_s = 0.0;  // nor the error feedback (tested below)
    Predictor adaptive(pa);
    Predictor accel(paramsFor(PredictorKind::kConstantAcceleration));
    for (int i = 1; i <= 230; ++i) {
        adaptive.addSample(i * 1e-3, omega(i * 1e-3));
        accel.addSample(i * 1e-3, omega(i * 1e-3));
    }
    // The head rests after 20 ms; the true remaining angle is 0.5 * 8 * 0.02^2 = 1.6 mrad.
    const double h = 0.1;
    const Eigen::Quaterniond truth = quatFromRotationVector(Eigen::Vector3d(0, 0.5 * 8.0 * 0.02 * 0.02, 0));
    CHECK_THAT(adaptive.predict(Eigen::Quaterniond::Identity(), h), IsNearRotation(truth, 1e-6));
    CHECK(angleBetween(accel.predict(Eigen::Quaterniond::Identity(), h), truth) > 0.01);
}

TEST_CASE("the adaptive predictor's error feedback learns the scale of its alpha term", "[predict]") {
    // Constant angular acceleration: with no decay and no jerk the model is exact at alpha gain 1, so a predictor
    // told to use half the acceleration must learn k = 2 from its own past errors, and then predict exactly.
    const Eigen::Vector3d w0(0.5, 1.0, -0.3), a(2.0, -1.0, 0.5);
    PredictionParams pa = paramsFor(PredictorKind::kAdaptive);
    pa.adaptive.accel_decay_s = 0.0;
    pa.adaptive.jerk_gain = 0.0;
    pa.adaptive.accel_gain = 0.5;
    pa.adaptive.jitter_speed_rad_s = 0.0;
    pa.adaptive.feedback_max_gain = 3.0;
    pa.adaptive.feedback_prior_rad2 = 1e-12;  // the alpha term here is small (x.x ~ 1e-6 rad^2)
    Predictor off_p = [&] {
        PredictionParams q = pa;
        q.adaptive.feedback_horizon_s = 0.0;
        return Predictor(q);
    }();
    Predictor fb(pa);
    for (int i = 1; i <= 1000; ++i) {
        const double t = i * 1e-3;
        fb.addSample(t, w0 + a * t);
        off_p.addSample(t, w0 + a * t);
    }
    CHECK(fb.feedbackGain() == Approx(2.0).margin(0.05));
    CHECK(off_p.feedbackGain() == 1.0);
    const double h = 0.04;
    const Eigen::Vector3d w1 = w0 + a * 1.0;
    const Eigen::Quaterniond truth = quatFromRotationVector(constantAccelerationRotation(w1, a, h));
    // Left: the Magnus term h^3/12 omega x alpha, which (4) does not model (about 5e-5 rad here).
    CHECK(angleBetween(fb.predict(Eigen::Quaterniond::Identity(), h), truth) < 1e-4);
    CHECK(angleBetween(off_p.predict(Eigen::Quaterniond::Identity(), h), truth) > 5e-4);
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
