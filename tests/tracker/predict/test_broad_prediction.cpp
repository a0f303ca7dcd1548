// Issue 17, point 5: on the shared BROAD files, per group (fast 07/09/21, slow 01/03/05, translation 11/15) and
// horizon (20, 40, 60 ms), riftlab's predictor (4) has the lowest mean and the lowest p99 of all predictors, a worst
// error no larger than that of no prediction, and no more rest jitter than constant velocity. The paper's protocol:
// the filter's own estimate `horizon` later is the truth (evaluatePrediction, behind `riftlab eval prediction`).
#include <catch2/catch.hpp>
#include <string>

#include "tracker/eval/prediction_eval.hpp"
#include "tracker/log/log_reader.hpp"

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

void checkGroup(const std::vector<std::string>& names) {
    const auto tracks = load(names);
    std::vector<const eval::OrientationTrack*> ptrs;
    for (const auto& t : tracks) ptrs.push_back(&t);
    const auto set = eval::defaultPredictorSet();  // none, velocity, acceleration, adaptive with their defaults
    eval::PredictionEvalParams ep;
    ep.horizons_s = {0.02, 0.04, 0.06};
    const auto res = eval::evaluatePrediction(ptrs, set, ep);
    const std::size_t nh = ep.horizons_s.size();
    REQUIRE(res.size() == set.size() * nh);
    auto at = [&](const char* name, std::size_t h) -> const eval::PredictionResult& {
        for (std::size_t k = 0; k < set.size(); ++k) {
            if (set[k].name == name) return res[k * nh + h];
        }
        FAIL("no predictor " << name);
        return res.front();
    };
    for (std::size_t h = 0; h < nh; ++h) {
        const auto& ours = at("adaptive", h);
        REQUIRE(ours.count > 1000);
        for (const char* other : {"none", "velocity", "acceleration"}) {
            const auto& o = at(other, h);
            INFO(names.front() << "... at " << ep.horizons_s[h] * 1e3 << " ms: adaptive mean " << ours.mean_deg
                               << " p99 " << ours.p99_deg << ", " << other << " mean " << o.mean_deg << " p99 "
                               << o.p99_deg);
            CHECK(ours.mean_deg < o.mean_deg);
            CHECK(ours.p99_deg < o.p99_deg);
        }
        INFO(names.front() << "... at " << ep.horizons_s[h] * 1e3 << " ms: worst adaptive " << ours.worst_deg
                           << " none " << at("none", h).worst_deg << "; rest jitter adaptive " << ours.rest_jitter_deg
                           << " velocity " << at("velocity", h).rest_jitter_deg);
        CHECK(ours.worst_deg <= at("none", h).worst_deg);
        REQUIRE(ours.rest_count > 100);
        CHECK(ours.rest_jitter_deg <= at("velocity", h).rest_jitter_deg);
    }
}

}  // namespace

TEST_CASE("BROAD fast rotation 07, 09, 21: the adaptive predictor is never worse", "[predict][broad]") {
    checkGroup({"07_undisturbed_fast_rotation_B", "09_undisturbed_fast_rotation_with_breaks_B",
                "21_undisturbed_fast_combined"});
}

TEST_CASE("BROAD slow rotation 01, 03, 05: the adaptive predictor is never worse", "[predict][broad]") {
    checkGroup({"01_undisturbed_slow_rotation_A", "03_undisturbed_slow_rotation_C",
                "05_undisturbed_slow_rotation_with_breaks_B"});
}

TEST_CASE("BROAD translation 11, 15: the adaptive predictor is never worse", "[predict][broad]") {
    checkGroup({"11_undisturbed_slow_translation_B", "15_undisturbed_fast_translation_A"});
}
