#include "tracker/predict/predictor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tracker/math.hpp"

namespace riftlab::tracker {

namespace {

// v scaled down to length at most max_norm.
Eigen::Vector3d clampNorm(const Eigen::Vector3d& v, double max_norm) {
    const double n = v.norm();
    return n > max_norm ? Eigen::Vector3d(v * (max_norm / n)) : v;
}

}  // namespace

const char* predictorName(PredictorKind kind) {
    switch (kind) {
        case PredictorKind::kNone:
            return "none";
        case PredictorKind::kConstantVelocity:
            return "velocity";
        case PredictorKind::kConstantAcceleration:
            return "acceleration";
        case PredictorKind::kAdaptive:
            return "adaptive";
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
    // tests/tracker/predict/test_predictor.cpp).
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
        return makeError(ErrorCode::kInvalidArgument, "prediction window " + std::to_string(window) +
                                                          " is longer than " + std::to_string(kMaxWindow) + " samples");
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
    if (!(ap.accel_window_s > 0.0) || !(ap.max_speed_rad_s >= 0.0) || !(ap.max_accel_rad_s2 >= 0.0) ||
        !(ap.max_jerk_rad_s3 >= 0.0) || !(ap.secant_factor >= 0.0) || !(ap.feedback_tau_s >= 0.0) ||
        !(ap.feedback_prior_rad2 > 0.0) || !(ap.feedback_max_gain >= 0.0) || !(ap.still_speed_rad_s >= 0.0) ||
        !(ap.jitter_speed_rad_s >= 0.0)) {
        return makeError(ErrorCode::kInvalidArgument,
                         "adaptive predictor: the window must be > 0 s, the limits, gains, speeds and tau >= 0, the "
                         "prior > 0");
    }
    if (ap.jitter_speed_rad_s > 0.0 && !(ap.still_speed_rad_s < ap.jitter_speed_rad_s)) {
        return makeError(ErrorCode::kInvalidArgument,
                         "adaptive predictor: still_speed_rad_s (no prediction up to it) must be below "
                         "jitter_speed_rad_s (the full horizon from it), or jitter_speed_rad_s 0 (no schedule)");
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
    speed_ = 0.0;
    secant_accel_ = 0.0;
    adaptive_dt_s_ = 0.0;
    cum_rot_.setZero();
    for (auto& v : fb_cum_) v.setZero();
    for (auto& f : fb_) {
        f = Feedback{};
        for (auto& v : f.v) v.setZero();  // Eigen does not zero on construction
        for (auto& x : f.x) x.setZero();
    }
}

void Predictor::rebuildAdaptive(double dt_s) {
    // A cubic fit: its derivative lags much less than a low-order one, and its second derivative gives the jerk.
    const int n = std::clamp(static_cast<int>(std::lround(params_.adaptive.accel_window_s / dt_s)) + 1, 4,
                             static_cast<int>(kMaxWindow));
    auto a = makeFir(n, 3, 1);
    auto j = makeFir(n, 3, 2);
    if (a && j) {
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
            const auto& ap = params_.adaptive;
            const double dt = periodOver(16);
            if (dt > 0.0 && (adaptive_dt_s_ <= 0.0 || std::abs(dt - adaptive_dt_s_) > 0.05 * adaptive_dt_s_)) {
                rebuildAdaptive(dt);
            }
            omega_ = omega_head;  // smoothing omega only adds lag at these rates
            alpha_.setZero();
            jerk_.setZero();
            secant_accel_ = 0.0;
            if (adaptive_dt_s_ > 0.0 && count_ >= aacc_.n) {
                const double dta = periodOver(aacc_.n);
                if (dta > 0.0) {
                    // Both derivatives of the same fit in one pass over the window.
                    const Eigen::Vector3d* w = &ring_[static_cast<std::size_t>(pos_ + kMaxWindow - aacc_.n)];
                    Eigen::Vector3d sa = Eigen::Vector3d::Zero(), sj = Eigen::Vector3d::Zero();
                    for (int i = 0; i < aacc_.n; ++i) {
                        sa += aacc_.c[static_cast<std::size_t>(i)] * w[i];
                        sj += ajerk_.c[static_cast<std::size_t>(i)] * w[i];
                    }
                    alpha_ = clampNorm(sa / dta, ap.max_accel_rad_s2);
                    jerk_ = clampNorm(sj / (dta * dta), ap.max_jerk_rad_s3);
                    secant_accel_ = (omega_head - w[0]).norm() / (dta * (aacc_.n - 1));
                }
            }
            break;
        }
    }
    speed_ = omega_.norm();
    if (params_.kind == PredictorKind::kAdaptive && params_.adaptive.feedback_tau_s > 0.0 && adaptive_dt_s_ > 0.0) {
        updateFeedback(t_s);
    }
}

void Predictor::updateFeedback(double t_s) {
    const auto& ap = params_.adaptive;
    const int now = (pos_ - 1 + kMaxWindow) % kMaxWindow;
    const double prev_t = ring_t_[static_cast<std::size_t>((now - 1 + kMaxWindow) % kMaxWindow)];
    const double w = count_ > 1 ? std::min(1.0, (t_s - prev_t) / ap.feedback_tau_s) : 1.0;
    const double p = ap.feedback_prior_rad2;
    for (int m = 0; m < kFeedbackHorizons; ++m) {
        Feedback& f = fb_[static_cast<std::size_t>(m)];
        const int n_back =
            std::clamp(static_cast<int>(std::lround(kFeedbackHorizonS[static_cast<std::size_t>(m)] / adaptive_dt_s_)),
                       1, static_cast<int>(kMaxWindow) - 1);
        if (count_ > n_back) {
            const std::size_t o = static_cast<std::size_t>((now - n_back + kMaxWindow) % kMaxWindow);
            // The rotation the gyro measured since the old sample (head frame of the old sample, to first order).
            const Eigen::Vector3d e = cum_rot_ - fb_cum_[o];
            const Eigen::Vector3d& v = f.v[o];
            const Eigen::Vector3d& x = f.x[o];
            f.vv += w * (v.squaredNorm() - f.vv);
            f.vx += w * (v.dot(x) - f.vx);
            f.xx += w * (x.squaredNorm() - f.xx);
            f.ve += w * (v.dot(e) - f.ve);
            f.xe += w * (x.dot(e) - f.xe);
            if (!std::isfinite(f.vv + f.vx + f.xx + f.ve + f.xe)) {  // clean recovery
                f.vv = f.vx = f.xx = f.ve = f.xe = 0.0;
            }
            // Least squares with the prior (c_v, c_x) = (1, 1): (S + p I) c = s + p (1, 1).
            const double a11 = f.vv + p, a12 = f.vx, a22 = f.xx + p;
            const double b1 = f.ve + p, b2 = f.xe + p;
            const double det = a11 * a22 - a12 * a12;
            double cv = det > 0.0 ? (b1 * a22 - b2 * a12) / det : 1.0;
            cv = std::clamp(cv, 0.0, 1.0);
            // c_x given the (clamped) c_v.
            f.c_v = cv;
            f.c_x = std::clamp((b2 - a12 * cv) / a22, 0.0, ap.feedback_max_gain);
        }
        // The extrapolation made now at this horizon (full horizon, gains 1), split into its two parts.
        adaptiveParts(kFeedbackHorizonS[static_cast<std::size_t>(m)], f.v[static_cast<std::size_t>(now)],
                      f.x[static_cast<std::size_t>(now)]);
    }
}

void Predictor::gainsFor(double h, double& c_v, double& c_x) const {
    c_v = 1.0;
    c_x = 1.0;
    if (!(params_.adaptive.feedback_tau_s > 0.0)) return;
    const auto& H = kFeedbackHorizonS;
    if (h <= H.front()) {
        c_v = fb_.front().c_v;
        c_x = fb_.front().c_x;
        return;
    }
    for (int m = 1; m < kFeedbackHorizons; ++m) {
        const std::size_t i = static_cast<std::size_t>(m);
        if (h <= H[i]) {
            const double u = std::log(h / H[i - 1]) / std::log(H[i] / H[i - 1]);
            c_v = fb_[i - 1].c_v + u * (fb_[i].c_v - fb_[i - 1].c_v);
            c_x = fb_[i - 1].c_x + u * (fb_[i].c_x - fb_[i - 1].c_x);
            return;
        }
    }
    c_v = fb_.back().c_v;
    c_x = fb_.back().c_x;
}

std::pair<double, double> Predictor::feedbackGains(double horizon_s) const {
    double c_v, c_x;
    gainsFor(horizon_s, c_v, c_x);
    return {c_v, c_x};
}

void Predictor::adaptiveParts(double h, Eigen::Vector3d& velocity_part, Eigen::Vector3d& accel_part) const {
    const auto& ap = params_.adaptive;
    velocity_part = omega_ * h;
    accel_part = alpha_ * (0.5 * h * h);
    accel_part += (ap.jerk_gain * h * h * h / 6.0) * jerk_;
    // No larger than a constant acceleration at the head's limit, or at what the fit window shows, would give.
    accel_part = clampNorm(accel_part, 0.5 * h * h * std::min(ap.max_accel_rad_s2, ap.secant_factor * secant_accel_));
}

double Predictor::horizonUsedS(double horizon_s) const {
    if (!(horizon_s > 0.0)) return 0.0;  // also NaN
    const double h = std::min(horizon_s, params_.max_horizon_s);
    const double speed = speed_;
    switch (params_.kind) {
        case PredictorKind::kNone:
            return 0.0;
        case PredictorKind::kConstantVelocity:
        case PredictorKind::kConstantAcceleration:
            if (!params_.shorten_horizon) return h;
            return h * horizonFraction(speed, params_.shorten_full_speed_rad_s, params_.shorten_min_fraction);
        case PredictorKind::kAdaptive: {
            const auto& ap = params_.adaptive;
            if (!(ap.jitter_speed_rad_s > 0.0)) return h;
            return h * horizonFraction(std::max(0.0, speed - ap.still_speed_rad_s),
                                       ap.jitter_speed_rad_s - ap.still_speed_rad_s, 0.0);
        }
    }
    return h;
}

Eigen::Vector3d Predictor::predictedRotation(double horizon_s) const {
    const double h = horizonUsedS(horizon_s);
    if (h <= 0.0) return Eigen::Vector3d::Zero();
    switch (params_.kind) {
        case PredictorKind::kNone:
            return Eigen::Vector3d::Zero();
        case PredictorKind::kConstantVelocity:
            return omega_ * h;
        case PredictorKind::kConstantAcceleration:
            return constantAccelerationRotation(omega_, params_.accel_scale * alpha_, h);
        case PredictorKind::kAdaptive: {
            Eigen::Vector3d v, x;
            adaptiveParts(h, v, x);
            double c_v, c_x;
            gainsFor(h, c_v, c_x);
            // Never faster on average than the head can turn, unless it already does.
            return clampNorm(c_v * v + c_x * x, std::max(speed_, params_.adaptive.max_speed_rad_s) * h);
        }
    }
    return Eigen::Vector3d::Zero();
}

Eigen::Quaterniond Predictor::predict(const Eigen::Quaterniond& world_from_head_now, double horizon_s) const {
    if (params_.kind == PredictorKind::kNone) return world_from_head_now;
    return (world_from_head_now * quatFromRotationVector(predictedRotation(horizon_s))).normalized();
}

}  // namespace riftlab::tracker
