// Predictive tracking (paper sec. 7): extrapolates world_from_head from the newest filter estimate to a target time,
// using the angular velocity history. Methods: (1) none, (2) constant angular velocity, (3) constant angular
// acceleration, both with Savitzky-Golay smoothing, and (4) "adaptive", riftlab's own (see docs/prediction.md).
// Frames: world_from_head, omega and alpha in the head frame. Units: s, rad/s, rad/s^2. Pure and deterministic.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "tracker/expected.hpp"
#include "tracker/predict/savitzky_golay.hpp"

namespace riftlab::tracker {

enum class PredictorKind {
    kNone,                  // (1) the newest estimate, unchanged
    kConstantVelocity,      // (2) rotate at the (smoothed) angular velocity for the horizon
    kConstantAcceleration,  // (3) let the angular velocity change at the (smoothed) angular acceleration
    kAdaptive,              // (4) riftlab's predictor: speed-adaptive smoothing and damped acceleration
};

// "none", "velocity", "acceleration", "adaptive" (the names of the eval JSON and the CLI).
const char* predictorName(PredictorKind kind);
std::optional<PredictorKind> predictorFromName(std::string_view name);

// Parameters of predictor (4): omega nearly raw, alpha and jerk from a 20 ms cubic Savitzky-Golay fit, the
// extrapolation omega(s) = omega + g_a alpha tau (1 - e^(-s/tau)) + g_j jerk s^2 / 2, horizon shortened when slow.
// Windows are in seconds, so one parameter set works at 1 kHz (DK1) and 285.7 Hz
// (BROAD); the number of samples is rounded from window / sample period.
struct AdaptivePredictorParams {
    double velocity_window_s = 0.0035;      // s, SG window for omega (order velocity_order): nearly raw. Default 3.5 ms
    int velocity_order = 1;                 // polynomial order of the omega fit. Default 1
    double accel_window_s = 0.020;          // s, SG window for alpha and jerk: a cubic fit (BROAD: 20 ms best). 20 ms
    int accel_order = 3;                    // polynomial order of the alpha fit. Default 3
    double accel_gain = 0.8;                // scale on the alpha term (BROAD: 0.8 beats 1.0 and 0.5). Default 0.8
    double accel_decay_s = 0.2;             // s, time constant of the decay of alpha over the horizon. Default 0.2
    bool stop_at_reversal = false;          // decelerating: the extrapolated speed stops at zero. Default off
    double jitter_speed_rad_s = 0.35;       // rad/s, below this the horizon shrinks (smoothstep). Default 0.35
    double jerk_gain = 0.4;                 // scale on the jerk term j h^3 / 6 (j from the alpha fit, order >= 2).
                                            // Default 0.4 (BROAD fast files: p99 7.4 -> 6.0 deg at 40 ms)
    double gain_full_speed_rad_s = 0.0;     // rad/s, alpha and jerk terms ramp in (smoothstep) up to this speed;
                                            // 0 = always full. Default 0
    // Error feedback (causal): the rotation the predictor extrapolated feedback_horizon_s ago is compared with the
    // rotation the gyro then measured (integral of omega over that interval), and the scale k on the alpha + jerk
    // terms is the exponentially weighted least-squares fit k = (<x.e> + prior) / (<x.x> + prior), x the alpha+jerk
    // part of the old extrapolation, e the measured rotation minus its velocity part; k clamped to
    // [feedback_min_gain, feedback_max_gain].
    double feedback_horizon_s = 0.04;       // s, horizon the feedback is measured at; 0 = off (k = 1). Default 40 ms
                                            // (BROAD slow 40 ms p99 2.044 -> 1.729 deg, fast 6.11 -> 5.52)
    double feedback_tau_s = 0.1;            // s, time constant of the exponential weights. Default 0.1
    double feedback_prior_rad2 = 1e-5;      // rad^2, pull towards k = 1 (weights average to 1). Default 1e-5
    double feedback_min_gain = 0.0;         // lower clamp of k. Default 0
    double feedback_max_gain = 1.2;         // upper clamp of k. Default 1.2
};

struct PredictionParams {
    PredictorKind kind = PredictorKind::kAdaptive;  // which method predict() uses. Default adaptive (4)
    double max_horizon_s = 0.2;             // s, horizons are clamped to [0, max]. Default 200 ms
    // Methods (2) and (3): Savitzky-Golay smoothing of omega, and for (3) its derivative.
    int velocity_window = 5;                // samples, SG window for omega; 1 = raw newest gyro. Default 5
    int velocity_order = 2;                 // SG order for omega (< velocity_window). Default 2
    int accel_window = 5;                   // samples, SG window for alpha (>= 2). Default 5
    int accel_order = 2;                    // SG order for alpha (1 .. accel_window-1). Default 2
    double accel_scale = 1.0;               // method (3): scale on the alpha term (0.5 = "halved"). Default 1
    // Horizon shortening for slow rotation (methods 2, 3): horizon * (min + (1-min) * smoothstep(|omega| / full)).
    bool shorten_horizon = true;            // Default on (the paper shortens for slow rotation)
    double shorten_full_speed_rad_s = 0.3;  // rad/s, speed from which the full horizon is used. Default 0.3
    double shorten_min_fraction = 0.0;      // fraction of the horizon kept at rest. Default 0
    AdaptivePredictorParams adaptive;       // method (4)
};

// Smooth horizon schedule: min + (1 - min) * smoothstep(speed / full), with smoothstep(x) = x^2 (3 - 2x) on [0,1].
double horizonFraction(double speed_rad_s, double full_speed_rad_s, double min_fraction);

// Rotation vector (head frame, rad) of the motion whose angular velocity is omega + alpha * s for s in [0, h],
// to third order (the Magnus commutator term h^3/12 omega x alpha included).
Eigen::Vector3d constantAccelerationRotation(const Eigen::Vector3d& omega, const Eigen::Vector3d& alpha, double h_s);

struct PredictorDiagnostics {
    long samples = 0;            // samples seen since reset
    long rejected_samples = 0;   // non-finite or non-increasing times skipped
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
    void updateFeedback(double t_s, const Eigen::Vector3d& omega_head);

    PredictionParams params_;
    PredictorDiagnostics diag_;
    Fir vel_, acc_;            // methods 2 and 3 (sample windows)
    Fir avel_, aacc_, ajerk_;  // method 4 (built from the measured sample period)
    double adaptive_dt_s_ = 0; // period the adaptive FIRs were built for
    // History of omega, stored twice (at i and i + kMaxWindow) so the newest n samples are contiguous.
    std::array<Eigen::Vector3d, 2 * kMaxWindow> ring_{};
    std::array<double, kMaxWindow> ring_t_{};
    int pos_ = 0;    // next write slot in [0, kMaxWindow)
    int count_ = 0;  // samples stored, <= kMaxWindow
    double t_last_ = 0.0;
    Eigen::Vector3d omega_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d alpha_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d jerk_ = Eigen::Vector3d::Zero();  // rad/s^3, method 4 with jerk_gain
    Eigen::Vector3d raw_omega_ = Eigen::Vector3d::Zero();
    double speed_ = 0.0;  // |omega_|
    // Error feedback of method (4): per ring slot the integral of omega up to that sample and the two parts of the
    // extrapolation made there at feedback_horizon_s; weighted sums and the resulting scale.
    std::array<Eigen::Vector3d, kMaxWindow> fb_cum_{};
    std::array<Eigen::Vector3d, kMaxWindow> fb_v_{};
    std::array<Eigen::Vector3d, kMaxWindow> fb_x_{};
    Eigen::Vector3d cum_rot_ = Eigen::Vector3d::Zero();  // rad, integral of omega since reset
    double fb_sxy_ = 0.0, fb_sxx_ = 0.0;                 // rad^2, weighted means
    double fb_gain_ = 1.0;                               // k
public:
    double feedbackGain() const { return fb_gain_; }  // the scale k on the alpha + jerk terms of (4) now
};

}  // namespace riftlab::tracker
