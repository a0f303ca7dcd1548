// Prediction evaluation, the paper's protocol (sec. 7): at every sample predict the orientation `horizon` ahead,
// then compare with the filter's own estimate once that time has come. Pure function over an in-memory sequence of
// filter outputs (run the filter once, then evaluate any predictor set on its output: the tuning UI re-runs this
// while a slider moves). Frames: world_from_head; omega in the head frame. Units: s, rad/s; results in degrees.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "tracker/frames.hpp"
#include "tracker/fusion/display_orientation.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/imu_sample.hpp"
#include "tracker/predict/predictor.hpp"

namespace riftlab::tracker::eval {

struct OrientationSample {
    double t_s = 0.0;                                                     // s
    Eigen::Quaterniond world_from_head = Eigen::Quaterniond::Identity();  // the display orientation (what is shown)
    Eigen::Vector3d omega_head = Eigen::Vector3d::Zero();                 // rad/s, bias-corrected, head frame
    bool movement = true;  // BROAD's movement flag (true elsewhere); used only with movement_only
};

// A track's samples as columns (65 bytes per sample against 80 for an OrientationSample, padded for the quaternion's
// alignment): operator[], front() and back() give the OrientationSample pushed there.
class OrientationSamples {
public:
    std::size_t size() const { return t_s.size(); }
    bool empty() const { return t_s.empty(); }
    void reserve(std::size_t n) {
        t_s.reserve(n);
        world_from_head.reserve(n);
        omega_head.reserve(n);
        movement.reserve(n);
    }
    void push_back(const OrientationSample& s) {
        t_s.push_back(s.t_s);
        world_from_head.push_back(s.world_from_head);
        omega_head.push_back(s.omega_head);
        movement.push_back(s.movement ? 1 : 0);
    }
    OrientationSample operator[](std::size_t i) const {
        return {t_s[i], world_from_head[i], omega_head[i], movement[i] != 0};
    }
    OrientationSample front() const { return (*this)[0]; }
    OrientationSample back() const { return (*this)[size() - 1]; }

    std::vector<double> t_s;                          // s
    std::vector<Eigen::Quaterniond> world_from_head;  // the display orientation
    std::vector<Eigen::Vector3d> omega_head;          // rad/s
    std::vector<std::uint8_t> movement;               // 0/1
};

struct OrientationTrack {
    std::string name;
    OrientationSamples samples;  // strictly increasing t_s
};

// Runs the filter and the display orientation over the samples, as the tracker does, and records the display
// orientation after each accepted sample (rejected samples are left out): predictions are scored on what the wearer
// is shown. movement, when not empty, is copied per input sample.
OrientationTrack runFilter(const std::string& name, const std::vector<ImuSample>& samples, const FusionParams& params,
                           const std::vector<bool>& movement = {}, const DisplayParams& display = {});

// The same over any indexed input without copying it: sample(i) gives input i (an ImuSample), moving(i) its movement
// flag, for i < count (eval prediction filters a log's records in place).
template <class SampleAt, class MovingAt>
OrientationTrack runFilterOver(const std::string& name, std::size_t count, SampleAt&& sample, MovingAt&& moving,
                               const FusionParams& params, const DisplayParams& display = {}) {
    OrientationTrack tr;
    tr.name = name;
    tr.samples.reserve(count);
    Fusion f(params);
    DisplayOrientation shown(display);
    for (std::size_t i = 0; i < count; ++i) {
        if (!sampleUsed(f.update(sample(i)))) continue;
        shown.update(f.diagnostics().dt_s, f.angularVelocityImu(), f.worldFromImu(), f.diagnostics().yaw_north_rad,
                     f.diagnostics().reacquiring);
        OrientationSample o;
        o.t_s = f.timeS();
        o.world_from_head = shown.worldFromImu() * kHeadFromImu.conjugate();
        o.omega_head = kHeadFromImu * f.angularVelocityImu();
        o.movement = moving(i);
        tr.samples.push_back(o);
    }
    return tr;
}

struct PredictorConfig {
    std::string name;         // reported name ("none", "velocity", "acceleration", "adaptive", or any label)
    PredictionParams params;  // params.kind selects the method
};

// The four predictors with their default parameters: none, velocity, acceleration, adaptive.
std::vector<PredictorConfig> defaultPredictorSet();

struct PredictionEvalParams {
    std::vector<double> horizons_s = {0.02, 0.04, 0.06, 0.1};  // s
    double rest_speed_rad_s = 0.05;                            // rad/s, "still" when |omega| stays below this ...
    double rest_window_s = 0.2;                                // s, ... within +-window/2 of the sample
    bool movement_only = false;  // errors only over samples with movement == true (BROAD protocol)
    double skip_start_s = 0.5;   // s, samples before this (filter start-up) are not scored
};

struct PredictionResult {
    std::string predictor;
    double horizon_s = 0.0;
    double mean_deg = 0.0;         // mean angle error, deg
    double p99_deg = 0.0;          // 99th percentile, deg
    double worst_deg = 0.0;        // maximum, deg
    double rest_jitter_deg = 0.0;  // RMS angle between the prediction and the unpredicted estimate, still samples
    long count = 0;                // scored predictions (pooled over the tracks)
    long rest_count = 0;           // still samples in the jitter figure
};

// Pooled over all tracks: one result per (predictor, horizon), predictors outer, horizons inner.
std::vector<PredictionResult> evaluatePrediction(const std::vector<const OrientationTrack*>& tracks,
                                                 const std::vector<PredictorConfig>& predictors,
                                                 const PredictionEvalParams& params);

// The same pooled evaluation fed one track at a time, so that the tracks need not stay in memory (`riftlab eval
// prediction` over many files): add() the tracks in order, then results(). Sums are taken in the same order, so the
// results are those of evaluatePrediction over the same tracks, to the last bit, whenever exact() holds.
// The p99 needs the pooled errors (a float per scored sample, predictor and horizon). By default every one is kept
// (exact() always holds). With tail_margin in (0, 1), the errors below the histogram bin (1/8 octave) holding rank
// tail_margin * count of those seen so far are dropped after each track and only counted: the p99 is exact as long
// as no dropped error is at or above its rank, which exact() tells; otherwise run the tracks again with
// floors = p99Floors() (errors below a floor dropped from the start), which is exact by construction.
class PredictionEvaluator {
public:
    PredictionEvaluator(std::vector<PredictorConfig> predictors, PredictionEvalParams params, double tail_margin = 0.0,
                        std::vector<std::uint32_t> floors = {});
    void reserve(std::size_t samples);  // room for this many errors per predictor and horizon (keep-all mode)
    void add(const OrientationTrack& track);
    std::vector<PredictionResult> results();       // one per (predictor, horizon), predictors outer, horizons inner
    bool exact() const;                            // every p99 of results() is the one over all errors
    std::vector<std::uint32_t> p99Floors() const;  // per (predictor, horizon): for a second, exact run

    struct Accum {
        std::vector<float> errors_deg;    // the scored errors at or above `floor` (order keys)
        std::vector<std::uint32_t> hist;  // scored errors per bin of the order key (tail mode only)
        std::uint32_t floor = 0;
        long count = 0;  // scored errors
        long below = 0;  // scored errors below the floor (dropped)
        double sum_deg = 0.0;
        double worst_deg = 0.0;
        double jitter_sq_sum = 0.0;
        long rest = 0;
    };

private:
    std::vector<PredictorConfig> predictors_;
    PredictionEvalParams params_;
    double tail_margin_;
    bool fixed_floors_;
    std::vector<Accum> acc_;
    std::vector<char> is_none_;
    void push(Accum& a, double e);
    void raiseFloors();
};

// Per-sample error series of one track at one horizon, for plots (Fig. 9): error_deg[p][i] for predictor p at
// sample i, NaN where the target time is past the end of the track.
struct PredictionSeries {
    std::vector<double> t_s;
    std::vector<std::vector<float>> error_deg;
};
PredictionSeries predictionErrorSeries(const OrientationTrack& track, const std::vector<PredictorConfig>& predictors,
                                       double horizon_s);

// Still samples of a track (|omega| below the threshold within +-window/2).
std::vector<bool> stillMask(const OrientationTrack& track, double rest_speed_rad_s, double rest_window_s);

}  // namespace riftlab::tracker::eval
