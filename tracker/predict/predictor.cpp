#include "tracker/predict/predictor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tracker/math.hpp"

namespace riftlab::tracker {

namespace {

// Angle travelled along one axis in time h when the rate starts at w and changes at a * exp(-s / tau)
// (tau <= 0: no decay). With stop, a deceleration never takes the rate past zero: the motion stops there.
double axisDisplacement(double w, double a, double tau, double h, bool stop) {
    auto disp = [&](double s) {
        if (tau <= 0.0) return w * s + 0.5 * a * s * s;
        const double x = s / tau;
        // a * tau^2 * (x - 1 + e^-x); a series for small x (no cancellation, no exp: error < x^8 / 40320).
        const double g = x < 0.25 ? x * x * (0.5 - x * (1.0 / 6 - x * (1.0 / 24 - x * (1.0 / 120 - x * (1.0 / 720 - x / 5040)))))
                                  : x - 1.0 + std::exp(-x);
        return w * s + a * tau * tau * g;
    };
    if (stop && w * a < 0.0) {
        // Rate after s: w + a * tau * (1 - e^{-s/tau}) (or w + a s). Find when it reaches zero, if within h.
        double s_stop;
        if (tau <= 0.0) {
            s_stop = -w / a;
        } else {
            const double r = -w / (a * tau);  // needed fraction 1 - e^{-s/tau}
            s_stop = r < 1.0 ? -tau * std::log(1.0 - r) : h + 1.0;
        }
        if (s_stop < h) return disp(s_stop);
    }
    return disp(h);
}

}  // namespace

const char* predictorName(PredictorKind kind) {
    switch (kind) {
        case PredictorKind::kNone: return "none";
        case PredictorKind::kConstantVelocity: return "velocity";
        case PredictorKind::kConstantAcceleration: return "acceleration";
        case PredictorKind::kAdaptive: return "adaptive";
    }
    return "none";
}

std::optional<PredictorKind> predictorFromName(std::string_view name) {
    for (PredictorKind k : {PredictorKind::kNone, PredictorKind::kConstantVelocity,
                            PredictorKind::kConstantAcceleration, PredictorKind::kAdaptive}) {
        if (name == predictorName(k)) return k;
    }
    return std::nullopt;
}

double horizonFraction(double speed_rad_s, double full_speed_rad_s, double min_fraction) {
    if (!(full_speed_rad_s > 0.0)) return 1.0;
    const double x = std::clamp(speed_rad_s / full_speed_rad_s, 0.0, 1.0);
    const double s = x * x * (3.0 - 2.0 * x);
    return min_fraction + (1.0 - min_fraction) * s;
}

Eigen::Vector3d constantAccelerationRotation(const Eigen::Vector3d& omega, const Eigen::Vector3d& alpha, double h) {
    // Magnus expansion of q' = q * (0, omega(s)/2) with omega(s) = omega + alpha s: the first term is the integral of
    // omega, the second the commutator term (h^3 / 12) omega x alpha (sign checked against numeric integration in
    // tests/predict/test_predictor.cpp).
    return omega * h + alpha * (0.5 * h * h) + omega.cross(alpha) * (h * h * h / 12.0);
}

Predictor::Predictor(const PredictionParams& params) {
    if (!setParams(params)) {
        // Fall back to the defaults rather than keep an unusable filter; setParams() reports the error to callers
        // that check it.
        (void)setParams(PredictionParams{});
    }
    reset();
}

Expected<Predictor::Fir> Predictor::makeFir(int window, int order, int derivative) const {
    if (window > kMaxWindow) {
        return makeError(ErrorCode::kInvalidArgument,
                         "prediction window " + std::to_string(window) + " is longer than " +
                             std::to_string(kMaxWindow) + " samples");
    }
    auto c = savitzkyGolayCoefficients(window, order, derivative, window - 1);
    if (!c) return c.error();
    Fir f;
    f.n = window;
    f.c = std::move(*c);
    return f;
}

Expected<void> Predictor::setParams(const PredictionParams& p) {
    if (!(p.max_horizon_s >= 0.0) || !std::isfinite(p.max_horizon_s)) {
        return makeError(ErrorCode::kInvalidArgument, "max_horizon_s must be a finite value >= 0");
    }
    auto v = makeFir(p.velocity_window, p.velocity_order, 0);
    if (!v) return v.error();
    auto a = makeFir(p.accel_window, p.accel_order, 1);
    if (!a) return a.error();
    const auto& ap = p.adaptive;
    if (!(ap.velocity_window_s > 0.0) || !(ap.accel_window_s > 0.0) || ap.velocity_order < 0 || ap.accel_order < 1) {
        return makeError(ErrorCode::kInvalidArgument,
                         "adaptive predictor: windows must be > 0 s, velocity order >= 0, accel order >= 1");
    }
    params_ = p;
    vel_ = std::move(*v);
    acc_ = std::move(*a);
    adaptive_dt_s_ = 0.0;  // rebuilt from the sample period at the next sample
    return {};
}

void Predictor::reset() {
    diag_ = PredictorDiagnostics{};
    pos_ = 0;
    count_ = 0;
    t_last_ = 0.0;
    omega_.setZero();
    alpha_.setZero();
    jerk_.setZero();
    raw_omega_.setZero();
    speed_ = 0.0;
    adaptive_dt_s_ = 0.0;
    cum_rot_.setZero();
    for (auto& v : fb_cum_) v.setZero();
    for (auto& v : fb_v_) v.setZero();
    for (auto& v : fb_x_) v.setZero();
    fb_sxy_ = 0.0;
    fb_sxx_ = 0.0;
    fb_gain_ = 1.0;
}

void Predictor::rebuildAdaptive(double dt_s) {
    const auto& ap = params_.adaptive;
    auto samples = [&](double window_s, int min_n) {
        const int n = static_cast<int>(std::lround(window_s / dt_s)) + 1;
        return std::clamp(n, min_n, static_cast<int>(kMaxWindow));
    };
    const int nv = samples(ap.velocity_window_s, ap.velocity_order + 1);
    const int na = samples(ap.accel_window_s, ap.accel_order + 1);
    auto v = makeFir(nv, std::min(ap.velocity_order, nv - 1), 0);
    auto a = makeFir(na, std::min(ap.accel_order, na - 1), 1);
    auto j = makeFir(na, std::min(ap.accel_order, na - 1), std::min(2, std::min(ap.accel_order, na - 1)));
    if (v && a && j) {
        avel_ = std::move(*v);
        aacc_ = std::move(*a);
        ajerk_ = std::move(*j);
        adaptive_dt_s_ = dt_s;
    }
}

Eigen::Vector3d Predictor::apply(const Fir& f) const {
    // Newest sample is at ring index pos_ - 1 (+ kMaxWindow copy keeps the window contiguous).
    const int start = pos_ + kMaxWindow - f.n;  // oldest of the window, in the doubled ring
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    const Eigen::Vector3d* w = &ring_[static_cast<std::size_t>(start)];
    for (int i = 0; i < f.n; ++i) s += f.c[static_cast<std::size_t>(i)] * w[i];
    return s;
}

void Predictor::addSample(double t_s, const Eigen::Vector3d& omega_head) {
    if (!std::isfinite(t_s) || !omega_head.allFinite() || (diag_.samples > 0 && t_s <= t_last_)) {
        ++diag_.rejected_samples;
        return;
    }
    ring_[static_cast<std::size_t>(pos_)] = omega_head;
    ring_[static_cast<std::size_t>(pos_ + kMaxWindow)] = omega_head;
    ring_t_[static_cast<std::size_t>(pos_)] = t_s;
    if (diag_.samples > 0) cum_rot_ += omega_head * (t_s - t_last_);
    fb_cum_[static_cast<std::size_t>(pos_)] = cum_rot_;
    pos_ = (pos_ + 1) % kMaxWindow;
    count_ = std::min(count_ + 1, static_cast<int>(kMaxWindow));
    t_last_ = t_s;
    ++diag_.samples;
    raw_omega_ = omega_head;

    // Mean sample period over the window (time of the n-th newest sample).
    auto periodOver = [&](int n) {
        n = std::min(n, count_);
        if (n < 2) return 0.0;
        const int oldest = (pos_ - n + 2 * kMaxWindow) % kMaxWindow;
        return (t_s - ring_t_[static_cast<std::size_t>(oldest)]) / (n - 1);
    };

    switch (params_.kind) {
        case PredictorKind::kNone:
            omega_ = omega_head;
            alpha_.setZero();
            break;
        case PredictorKind::kConstantVelocity:
        case PredictorKind::kConstantAcceleration: {
            omega_ = count_ >= vel_.n ? apply(vel_) : omega_head;
            alpha_.setZero();
            if (params_.kind == PredictorKind::kConstantAcceleration && count_ >= acc_.n) {
                const double dt = periodOver(acc_.n);
                if (dt > 0.0) alpha_ = apply(acc_) / dt;
            }
            break;
        }
        case PredictorKind::kAdaptive: {
            const double dt = periodOver(16);
            if (dt > 0.0 && (adaptive_dt_s_ <= 0.0 || std::abs(dt - adaptive_dt_s_) > 0.05 * adaptive_dt_s_)) {
                rebuildAdaptive(dt);
            }
            if (adaptive_dt_s_ > 0.0 && count_ >= avel_.n) omega_ = apply(avel_);
            else omega_ = omega_head;
            if (adaptive_dt_s_ > 0.0 && count_ >= aacc_.n) {
                const double dta = periodOver(aacc_.n);
                jerk_.setZero();
                if (params_.adaptive.jerk_gain != 0.0 && dta > 0.0 && params_.adaptive.accel_order >= 2 &&
                    ajerk_.n == aacc_.n) {
                    // Both derivatives of the same fit in one pass over the window.
                    const Eigen::Vector3d* w = &ring_[static_cast<std::size_t>(pos_ + kMaxWindow - aacc_.n)];
                    Eigen::Vector3d sa = Eigen::Vector3d::Zero(), sj = Eigen::Vector3d::Zero();
                    for (int i = 0; i < aacc_.n; ++i) {
                        sa += aacc_.c[static_cast<std::size_t>(i)] * w[i];
                        sj += ajerk_.c[static_cast<std::size_t>(i)] * w[i];
                    }
                    alpha_ = sa / dta;
                    jerk_ = sj / (dta * dta);
                } else {
                    alpha_ = dta > 0.0 ? Eigen::Vector3d(apply(aacc_) / dta) : Eigen::Vector3d::Zero();
                }
            } else {
                alpha_.setZero();
                jerk_.setZero();
            }
            break;
        }
    }
    speed_ = omega_.norm();
    if (params_.kind == PredictorKind::kAdaptive && params_.adaptive.feedback_horizon_s > 0.0 &&
        adaptive_dt_s_ > 0.0) {
        updateFeedback(t_s, omega_head);
    }
}

void Predictor::updateFeedback(double t_s, const Eigen::Vector3d& /*omega_head*/) {
    const auto& ap = params_.adaptive;
    const int now = (pos_ - 1 + kMaxWindow) % kMaxWindow;
    const int n_back = std::clamp(static_cast<int>(std::lround(ap.feedback_horizon_s / adaptive_dt_s_)), 1,
                                  static_cast<int>(kMaxWindow) - 1);
    if (count_ > n_back) {
        const int old = (now - n_back + kMaxWindow) % kMaxWindow;
        const std::size_t o = static_cast<std::size_t>(old);
        // Measured rotation since the old sample, minus the velocity part of the old extrapolation.
        const Eigen::Vector3d e = (cum_rot_ - fb_cum_[o]) - fb_v_[o];
        const Eigen::Vector3d& x = fb_x_[o];
        const double w = ap.feedback_tau_s > 0.0 ? std::min(1.0, (t_s - ring_t_[static_cast<std::size_t>(
                                                                       (now - 1 + kMaxWindow) % kMaxWindow)]) /
                                                                       ap.feedback_tau_s)
                                                 : 1.0;
        fb_sxy_ += w * (x.dot(e) - fb_sxy_);
        fb_sxx_ += w * (x.squaredNorm() - fb_sxx_);
        const double prior = std::max(ap.feedback_prior_rad2, 1e-30);
        if (!std::isfinite(fb_sxy_) || !std::isfinite(fb_sxx_)) fb_sxy_ = fb_sxx_ = 0.0;  // clean recovery
        fb_gain_ = std::clamp((fb_sxy_ + prior) / (fb_sxx_ + prior), ap.feedback_min_gain, ap.feedback_max_gain);
    }
    // The extrapolation made now, at the feedback horizon (full horizon, k = 1), split into its two parts.
    adaptiveParts(ap.feedback_horizon_s, fb_v_[static_cast<std::size_t>(now)], fb_x_[static_cast<std::size_t>(now)]);
}

void Predictor::adaptiveParts(double h, Eigen::Vector3d& velocity_part, Eigen::Vector3d& accel_part) const {
    const auto& ap = params_.adaptive;
    const double ramp = horizonFraction(speed_, ap.gain_full_speed_rad_s, 0.0);
    const Eigen::Vector3d a = (ap.accel_gain * ramp) * alpha_;
    const double speed = speed_;
    velocity_part = omega_ * h;
    if (speed < 1e-9) {
        accel_part = a * (0.5 * h * h);
    } else {
        // Split alpha along omega (speeding up / slowing down, where reversals happen) and across it (the axis
        // turning), and extrapolate each with the decaying-acceleration model.
        const Eigen::Vector3d u = omega_ / speed;
        const double a_par = a.dot(u);
        const Eigen::Vector3d a_perp = a - a_par * u;
        const double along = axisDisplacement(speed, a_par, ap.accel_decay_s, h, ap.stop_at_reversal);
        const double across = axisDisplacement(0.0, 1.0, ap.accel_decay_s, h, false);
        accel_part = u * (along - speed * h) + a_perp * across;
    }
    if (ap.jerk_gain != 0.0) accel_part += (ap.jerk_gain * ramp * h * h * h / 6.0) * jerk_;
}

double Predictor::horizonUsedS(double horizon_s) const {
    if (!(horizon_s > 0.0)) return 0.0;  // also NaN
    const double h = std::min(horizon_s, params_.max_horizon_s);
    const double speed = speed_;
    switch (params_.kind) {
        case PredictorKind::kNone: return 0.0;
        case PredictorKind::kConstantVelocity:
        case PredictorKind::kConstantAcceleration:
            if (!params_.shorten_horizon) return h;
            return h * horizonFraction(speed, params_.shorten_full_speed_rad_s, params_.shorten_min_fraction);
        case PredictorKind::kAdaptive:
            return h * horizonFraction(speed, params_.adaptive.jitter_speed_rad_s, 0.0);
    }
    return h;
}

Eigen::Vector3d Predictor::predictedRotation(double horizon_s) const {
    const double h = horizonUsedS(horizon_s);
    if (h <= 0.0) return Eigen::Vector3d::Zero();
    switch (params_.kind) {
        case PredictorKind::kNone: return Eigen::Vector3d::Zero();
        case PredictorKind::kConstantVelocity: return omega_ * h;
        case PredictorKind::kConstantAcceleration:
            return constantAccelerationRotation(omega_, params_.accel_scale * alpha_, h);
        case PredictorKind::kAdaptive: {
            Eigen::Vector3d v, x;
            adaptiveParts(h, v, x);
            return v + fb_gain_ * x;
        }
    }
    return Eigen::Vector3d::Zero();
}

Eigen::Quaterniond Predictor::predict(const Eigen::Quaterniond& world_from_head_now, double horizon_s) const {
    if (params_.kind == PredictorKind::kNone) return world_from_head_now;
    return (world_from_head_now * quatFromRotationVector(predictedRotation(horizon_s))).normalized();
}

}  // namespace riftlab::tracker
