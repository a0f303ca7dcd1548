// Live comparison of every predictor (tracker::PredictorKind: none, velocity, acceleration, adaptive) on the samples
// the tracker sees: once per frame each predicts the orientation at the frame's target time; once the tracker's
// newest sample has passed that time, each prediction is scored against the orientation observed there (the
// tracker's history), as the demo scores the selected predictor. The selected predictor (the tracker's
// params().prediction.kind) is the tracker's own, so its errors are the demo's to the last bit; the others are
// tracker::Predictor copies with the same parameters (method switched), fed the tracker's history (time, omega_head
// of each accepted sample). Angles in deg, times in s on the tracker's clock.
//
// How to wire (the demo loop), one call per frame after the frame's samples are in the tracker and before the
// frame's poses are queried (so the selected predictor's prediction is the one shown):
//   ui::LiveComparison comparison(config.prediction, config.app.plot_window_s);   // next to the tracker
//   tuning.setComparison(&comparison);                       // the prediction-error plot then shows all predictors
//   per frame:  comparison.update(tracker, target_t_s);      // target: newest + fixed horizon, or the left eye's
//                                                            // mid-display time (timing.eye_mid_s[0]) in photons mode
//   on a config change (where tracker.setParams is called): comparison.setParams(config.prediction);
// A recenter, a tracker reset (time going back: a replay seek) or a jump forward (over 0.5 s of new samples in one
// update: a seek forward) are detected by update() itself: the pending predictions are dropped (a reset also clears
// the means).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "app/ui/plot_series.hpp"
#include "tracker/predict/predictor.hpp"
#include "tracker/tracker.hpp"

namespace riftlab::app::ui {

inline constexpr std::array<tracker::PredictorKind, 4> kComparedPredictors = {
    tracker::PredictorKind::kNone, tracker::PredictorKind::kConstantVelocity,
    tracker::PredictorKind::kConstantAcceleration, tracker::PredictorKind::kAdaptive};

struct ComparedPredictor {
    tracker::PredictorKind kind = tracker::PredictorKind::kNone;
    std::string name;                                                  // "none", "velocity", ...
    double last_error_deg = std::numeric_limits<double>::quiet_NaN();  // deg, newest scored error
    double sum_error_deg = 0.0;                                        // deg, since the last reset
    long scored = 0;                                                   // predictions scored since the last reset
    PlotSeries errors;                                                 // (target t_s, error deg) for the plot
    double meanDeg() const { return scored > 0 ? sum_error_deg / static_cast<double>(scored) : 0.0; }
};

class LiveComparison {
public:
    explicit LiveComparison(const tracker::PredictionParams& params = {}, double plot_window_s = 5.0);

    // The prediction parameters the tracker uses (each copy keeps its own kind). Invalid parameters leave the old.
    void setParams(const tracker::PredictionParams& params);
    // See the header comment. target_t_s non-finite: nothing is predicted this frame (scoring still happens).
    void update(const tracker::Tracker& tracker, double target_t_s);
    // Drops the pending predictions and the means (the plots too).
    void reset();

    const std::vector<ComparedPredictor>& predictors() const { return compared_; }
    // Index in predictors() of the tracker's kind at the last update().
    std::size_t selected() const { return selected_; }
    std::size_t pending() const { return pending_.size(); }
    void setPlotWindowS(double window_s);

private:
    static constexpr std::size_t kMaxPending = 1024;  // frames waiting for their target time
    static constexpr double kMaxGapS = 0.5;           // s, new samples in one update beyond this: a jump
    struct Pending {
        double target_t_s = 0.0;
        std::array<Eigen::Quaterniond, kComparedPredictors.size()> predicted;  // the selected one recentred
    };
    void feed(const tracker::Tracker& tracker);
    void score(const tracker::Tracker& tracker);

    tracker::PredictionParams params_;
    std::array<tracker::Predictor, kComparedPredictors.size()> copies_;
    std::vector<ComparedPredictor> compared_;
    std::deque<Pending> pending_;
    std::size_t selected_ = 0;
    double fed_t_s_ = -std::numeric_limits<double>::infinity();     // newest history time fed to the copies
    Eigen::Quaterniond recenter_ = Eigen::Quaterniond::Identity();  // the tracker's, as last seen
};

}  // namespace riftlab::app::ui
