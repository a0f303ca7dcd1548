// The whole-log prediction evaluation on every core: tracker::eval::evaluatePrediction is pure, so the predictors
// are split into groups that run on their own threads (threads live here in the app, never in tracker/).
#pragma once

#include <vector>

#include "tracker/eval/prediction_eval.hpp"

namespace riftlab::app {

// Same results, in the same order (predictors outer, horizons inner), as one evaluatePrediction call.
// threads = 0: one per hardware thread. Predictors in a group share the truth interpolation, so groups are
// as few as the threads allow.
std::vector<tracker::eval::PredictionResult> evaluatePredictionParallel(
    const std::vector<const tracker::eval::OrientationTrack*>& tracks,
    const std::vector<tracker::eval::PredictorConfig>& predictors, const tracker::eval::PredictionEvalParams& params,
    unsigned threads = 0);

}  // namespace riftlab::app
