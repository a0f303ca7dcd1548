// Predictive tracking (paper sec. 7): extrapolates world_from_head from the newest filter estimate to a target time,
// using the angular velocity history. Methods: (1) none, (2) constant angular velocity, (3) constant angular
// acceleration, both with Savitzky-Golay smoothing, and (4) "adaptive", riftlab's own (see docs/prediction.md).
// Frames: world_from_head, omega and alpha in the head frame. Units: s, rad/s, rad/s^2. Pure and deterministic.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "base/expected.hpp"
#include "tracker/predict/savitzky_golay.hpp"

namespace riftlab::tracker {

enum class PredictorKind {
    kNone,                  // (1) the newest estimate, unchanged
    kConstantVelocity,      // (2) rotate at the (smoothed) angular velocity for the horizon
    kConstantAcceleration,  // (3) let the angular velocity change at the (smoothed) angular acceleration
    kAdaptive,              // (4) riftlab's predictor: bounded acceleration and jerk, error feedback
};

// "none", "velocity", "acceleration", "adaptive" (the names of the eval JSON and the CLI).
const char* predictorName(PredictorKind kind);
std::optional<PredictorKind> predictorFromName(std::string_view name);

// Parameters of predictor (4), riftlab's (docs/prediction.md): omega is the newest sample; alpha and jerk come from
// one cubic Savitzky-Golay fit over accel_window_s; the extrapolation omega(s) = omega + alpha s + jerk_gain jerk s^2/2
// is bounded by what a head can do and by the velocity change the fit window shows; a causal error feedback scales
// its velocity part (towards no prediction) and its alpha + jerk part by what they recently earned. The window is in
// seconds, so one set works at 1 kHz (DK1) and 285.7 Hz (BROAD).
struct AdaptivePredictorParams {
    double accel_window_s = 0.020;  // s, window of the cubic SG fit for alpha and jerk
    double jerk_gain = 0.6;         // scale on the jerk term jerk s^2 / 2
    // Horizon schedule against jitter at rest: no prediction up to still_speed_rad_s (the gyro's noise and the bias
    // left at rest), the full horizon from jitter_speed_rad_s, a smoothstep in between; jitter_speed_rad_s = 0: the
    // full horizon at every speed. Otherwise still_speed_rad_s < jitter_speed_rad_s.
    double still_speed_rad_s = 0.03;    // rad/s, no prediction at or below this
    double jitter_speed_rad_s = 0.125;  // rad/s, the full horizon from this speed
    // Bounds on the extrapolation: what a head can do (docs/prediction.md cites the sources) ...
    double max_speed_rad_s = 13.6;    // rad/s, the extrapolation never speeds beyond max(|omega|, this). 780 deg/s
    double max_accel_rad_s2 = 931.0;  // rad/s^2, |alpha|; alpha + jerk part <= this h^2 / 2
    double max_jerk_rad_s3 = 7400.0;  // rad/s^3, |jerk|
    // ... and what the fit window shows: the alpha + jerk part is no larger than a constant acceleration of
    // secant_factor |omega(now) - omega(now - window)| / window would give.
    double secant_factor = 3.0;
    // Error feedback (causal): at fixed horizons (10, 20, 40, 80 ms) the velocity part v and the alpha + jerk part x
    // of the extrapolation are stored and, once that time has passed, compared with the rotation the gyro measured
    // (e, the integral of omega). Exponentially weighted least squares fit e = c_v v + c_x x, pulled towards
    // c_v = c_x = 1 by feedback_prior_rad2; c_v in [0, 1] (0: no prediction), c_x in [0, feedback_max_gain].
    // Gains for other horizons are interpolated in log(horizon).
    double feedback_tau_s = 0.1;        // s, time constant of the weights; 0 = feedback off (gains 1)
    double feedback_prior_rad2 = 1e-5;  // rad^2, pull towards gains of 1 (weights average to 1)
    double feedback_max_gain = 1.2;     // upper clamp of c_x
};

struct PredictionParams {
    PredictorKind kind = PredictorKind::kAdaptive;  // which method predict() uses
    double max_horizon_s = 0.2;                     // s, horizons are clamped to [0, max]
    // Methods (2) and (3): Savitzky-Golay smoothing of omega, and for (3) its derivative.
    int velocity_window = 5;   // samples, SG window for omega; 1 = raw newest gyro
    int velocity_order = 2;    // SG order for omega (< velocity_window)
    int accel_window = 5;      // samples, SG window for alpha (>= 2)
    int accel_order = 2;       // SG order for alpha (1 .. accel_window-1)
    double accel_scale = 1.0;  // method (3): scale on the alpha term (0.5 = "halved")
    // Horizon shortening for slow rotation (methods 2, 3): horizon * (min + (1-min) * smoothstep(|omega| / full)).
    bool shorten_horizon = true;            // the paper shortens for slow rotation
    double shorten_full_speed_rad_s = 0.3;  // rad/s, speed from which the full horizon is used
    double shorten_min_fraction = 0.0;      // fraction of the horizon kept at rest
    AdaptivePredictorParams adaptive;       // method (4)
};

// Smooth horizon schedule: min + (1 - min) * smoothstep(speed / full), with smoothstep(x) = x^2 (3 - 2x) on [0,1].
double horizonFraction(double speed_rad_s, double full_speed_rad_s, double min_fraction);

// Rotation vector (head frame, rad) of the motion whose angular velocity is omega + alpha * s for s in [0, h],
// to third order (the Magnus commutator term h^3/12 omega x alpha included).
Eigen::Vector3d constantAccelerationRotation(const Eigen::Vector3d& omega, const Eigen::Vector3d& alpha, double h_s);

struct PredictorDiagnostics {
    long samples = 0;           // samples seen since reset
    long rejected_samples = 0;  // non-finite or non-increasing times skipped
};

class Predictor {
public:
    static constexpr int kMaxWindow = 128;  // samples of history kept (any window is clamped to it)

    explicit Predictor(const PredictionParams& params = {});
    // Rejects an impossible SG window/order (the old parameters stay). Derived coefficients are recomputed.
    Expected<void> setParams(const PredictionParams& params);
    const PredictionParams& params() const { return params_; }
    void reset();

    // Feeds the filter's bias-corrected angular velocity (head frame) at time t_s. O(window) per call.
    void addSample(double t_s, const Eigen::Vector3d& omega_head);

    // world_from_head horizon_s after the newest sample, given the newest estimate. horizon_s is clamped to
    // [0, max_horizon_s] and then shortened by the schedule; horizonUsedS() gives the horizon actually applied.
    Eigen::Quaterniond predict(const Eigen::Quaterniond& world_from_head_now, double horizon_s) const;
    // The rotation (head frame, rotation vector) predict() applies for this horizon.
    Eigen::Vector3d predictedRotation(double horizon_s) const;
    double horizonUsedS(double horizon_s) const;

    Eigen::Vector3d omegaHead() const { return omega_; }  // smoothed angular velocity used, rad/s
    Eigen::Vector3d alphaHead() const { return alpha_; }  // smoothed angular acceleration used, rad/s^2
    double timeS() const { return t_last_; }
    const PredictorDiagnostics& diagnostics() const { return diag_; }

private:
    struct Fir {  // SG coefficients for the newest `n` samples, oldest first
        int n = 1;
        std::vector<double> c;
    };
    Expected<Fir> makeFir(int window, int order, int derivative) const;
    Eigen::Vector3d apply(const Fir& f) const;
    void rebuildAdaptive(double dt_s);
    // Predictor (4) at horizon h (not shortened): velocity part and alpha + jerk part (before the feedback scale).
    void adaptiveParts(double h_s, Eigen::Vector3d& velocity_part, Eigen::Vector3d& accel_part) const;
    void updateFeedback(double t_s);

    PredictionParams params_;
    PredictorDiagnostics diag_;
    Fir vel_, acc_;             // methods 2 and 3 (sample windows)
    Fir aacc_, ajerk_;          // method 4 (built from the measured sample period)
    double adaptive_dt_s_ = 0;  // period the adaptive FIRs were built for
    // History of omega, stored twice (at i and i + kMaxWindow) so the newest n samples are contiguous.
    std::array<Eigen::Vector3d, 2 * kMaxWindow> ring_{};
    std::array<double, kMaxWindow> ring_t_{};
    int pos_ = 0;    // next write slot in [0, kMaxWindow)
    int count_ = 0;  // samples stored, <= kMaxWindow
    double t_last_ = 0.0;
    Eigen::Vector3d omega_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d alpha_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d jerk_ = Eigen::Vector3d::Zero();  // rad/s^3, method 4
    double speed_ = 0.0;                              // |omega_|
    double secant_accel_ = 0.0;                       // rad/s^2, |omega(now) - omega(now - window)| / window (method 4)
    // Error feedback of method (4): per ring slot the integral of omega up to that sample and, per feedback
    // horizon, the two parts of the extrapolation made there; per horizon the weighted means and the gains.
    static constexpr int kFeedbackHorizons = 4;
    static constexpr std::array<double, kFeedbackHorizons> kFeedbackHorizonS = {0.01, 0.02, 0.04, 0.08};
    struct Feedback {
        std::array<Eigen::Vector3d, kMaxWindow> v{}, x{};  // rad, parts of the extrapolation made at each slot
        double vv = 0, vx = 0, xx = 0, ve = 0, xe = 0;     // rad^2, weighted means
        double c_v = 1.0, c_x = 1.0;
    };
    std::array<Eigen::Vector3d, kMaxWindow> fb_cum_{};
    std::array<Feedback, kFeedbackHorizons> fb_{};
    Eigen::Vector3d cum_rot_ = Eigen::Vector3d::Zero();  // rad, integral of omega since reset
    void gainsFor(double h_s, double& c_v, double& c_x) const;

public:
    // The feedback gains of (4) for a horizon: c_v on the velocity part, c_x on the alpha + jerk part.
    std::pair<double, double> feedbackGains(double horizon_s) const;
};

}  // namespace riftlab::tracker
