// Issue 3 acceptance: predictor (4) on the BROAD files, pooled, the paper's protocol (the filter's own estimate
// `horizon` later is the truth). Bounds are 10 % better than the best plain predictor of a grid on the same files.
#include <catch2/catch.hpp>

#include <string>

#include "tracker/eval/prediction_eval.hpp"
#include "tracker/log/imu_log.hpp"

using namespace riftlab::tracker;

namespace {

std::vector<eval::OrientationTrack> load(const std::vector<std::string>& names) {
    std::vector<eval::OrientationTrack> tracks;
    for (const std::string& n : names) {
        auto log = log::readImuLog(std::string(RIFTLAB_BROAD_DIR) + "/" + n + ".csv.gz");
        REQUIRE(log.ok());
        std::vector<ImuSample> samples;
        std::vector<bool> movement;
        for (const auto& r : log->records) {
            samples.push_back(r.sample);
            movement.push_back(r.movement);
        }
        tracks.push_back(eval::runFilter(n, samples, FusionParams{}, movement));
    }
    return tracks;
}

eval::PredictionResult run(const std::vector<eval::OrientationTrack>& tracks, PredictorKind kind, double h) {
    std::vector<const eval::OrientationTrack*> ptrs;
    for (const auto& t : tracks) ptrs.push_back(&t);
    PredictionParams p;
    p.kind = kind;
    eval::PredictionEvalParams ep;
    ep.horizons_s = {h};
    return eval::evaluatePrediction(ptrs, {{predictorName(kind), p}}, ep).front();
}

}  // namespace

TEST_CASE("BROAD fast rotation: adaptive predictor at 40 ms", "[predict][broad]") {
    const auto tracks = load({"07_undisturbed_fast_rotation_B", "09_undisturbed_fast_rotation_with_breaks_B",
                              "21_undisturbed_fast_combined"});
    const auto r = run(tracks, PredictorKind::kAdaptive, 0.04);
    INFO("mean " << r.mean_deg << " p99 " << r.p99_deg);
    CHECK(r.mean_deg <= 1.51);
    CHECK(r.p99_deg <= 6.4);
}

TEST_CASE("BROAD slow rotation: adaptive predictor at 40 and 20 ms", "[predict][broad]") {
    const auto tracks = load({"01_undisturbed_slow_rotation_A", "03_undisturbed_slow_rotation_C",
                              "05_undisturbed_slow_rotation_with_breaks_B"});
    const auto r40 = run(tracks, PredictorKind::kAdaptive, 0.04);
    INFO("40 ms: mean " << r40.mean_deg << " p99 " << r40.p99_deg);
    CHECK(r40.mean_deg <= 0.42);
    CHECK(r40.p99_deg <= 1.74);
    const auto r20 = run(tracks, PredictorKind::kAdaptive, 0.02);
    INFO("20 ms: mean " << r20.mean_deg);
    CHECK(r20.mean_deg <= 0.094);
    // No more jitter at rest than constant velocity with shortening.
    const auto v40 = run(tracks, PredictorKind::kConstantVelocity, 0.04);
    INFO("rest jitter 40 ms: adaptive " << r40.rest_jitter_deg << " velocity " << v40.rest_jitter_deg);
    CHECK(r40.rest_jitter_deg <= v40.rest_jitter_deg);
}
