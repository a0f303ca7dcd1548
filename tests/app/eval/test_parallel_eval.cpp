// evaluatePredictionParallel: the same results, in the same order, as one evaluatePrediction call.
#include <catch2/catch.hpp>
#include <cmath>

#include "app/eval/parallel_eval.hpp"
#include "tracker/math.hpp"

using namespace riftlab;

namespace {

// 5 s at 1 kHz of a head turning back and forth about a tilted axis (closed-form orientation and rate).
tracker::eval::OrientationTrack swingTrack(double amplitude = 1.0) {
    tracker::eval::OrientationTrack track;
    track.name = "swing";
    const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 1.0, 0.1).normalized();
    for (int i = 0; i < 5000; ++i) {
        const double t = i * 1e-3;
        const double angle = amplitude * (0.8 * std::sin(2.0 * t) + 0.1 * std::sin(7.0 * t));
        const double rate = amplitude * (1.6 * std::cos(2.0 * t) + 0.7 * std::cos(7.0 * t));
        tracker::eval::OrientationSample s;
        s.t_s = t;
        s.world_from_head = tracker::quatFromAxisAngle(axis, angle);
        s.omega_head = axis * rate;  // the axis is fixed, so the body rate is along it
        track.samples.push_back(s);
    }
    return track;
}

}  // namespace

TEST_CASE("parallel prediction evaluation equals the single call", "[app][eval]") {
    const tracker::eval::OrientationTrack track = swingTrack();
    const auto predictors = tracker::eval::defaultPredictorSet();
    tracker::eval::PredictionEvalParams params;
    params.horizons_s = {0.02, 0.05};
    const auto single = tracker::eval::evaluatePrediction({&track}, predictors, params);
    REQUIRE(single.size() == predictors.size() * 2);
    // Budget 0: one predictor at a time per thread (the memory-bounded split), as over many files.
    for (const auto& [threads, budget] :
         {std::pair{1u, 32u << 20}, {2u, 32u << 20}, {3u, 32u << 20}, {8u, 32u << 20}, {2u, 0u}, {3u, 0u}}) {
        CAPTURE(threads, budget);
        const auto par = app::evaluatePredictionParallel({&track}, predictors, params, threads, budget);
        REQUIRE(par.size() == single.size());
        for (std::size_t i = 0; i < single.size(); ++i) {
            CHECK(par[i].predictor == single[i].predictor);
            CHECK(par[i].horizon_s == single[i].horizon_s);
            CHECK(par[i].count == single[i].count);
            CHECK(par[i].mean_deg == single[i].mean_deg);
            CHECK(par[i].p99_deg == single[i].p99_deg);
            CHECK(par[i].worst_deg == single[i].worst_deg);
        }
    }
    // Not a vacuous comparison: the predictors differ on this motion.
    CHECK(single.front().mean_deg > 2.0 * single.back().mean_deg);
}

TEST_CASE("the one-track-at-a-time evaluator keeping only the upper tail gives evaluatePrediction's results",
          "[app][eval]") {
    // A fast track first, then slow ones: the errors dropped while only the fast track was seen lie above the pooled
    // p99 of all four, so a high margin must notice (exact() false) and its second pass must still be exact.
    std::vector<tracker::eval::OrientationTrack> tracks;
    for (double a : {1.0, 0.05, 0.03, 0.02}) tracks.push_back(swingTrack(a));
    std::vector<const tracker::eval::OrientationTrack*> ptrs;
    for (const auto& t : tracks) ptrs.push_back(&t);
    const auto predictors = tracker::eval::defaultPredictorSet();
    tracker::eval::PredictionEvalParams params;
    params.horizons_s = {0.02, 0.05};
    const auto all = tracker::eval::evaluatePrediction(ptrs, predictors, params);

    auto same = [&](const std::vector<tracker::eval::PredictionResult>& r) {
        REQUIRE(r.size() == all.size());
        for (std::size_t i = 0; i < all.size(); ++i) {
            CHECK(r[i].count == all[i].count);
            CHECK(r[i].mean_deg == all[i].mean_deg);
            CHECK(r[i].p99_deg == all[i].p99_deg);
            CHECK(r[i].worst_deg == all[i].worst_deg);
            CHECK(r[i].rest_jitter_deg == all[i].rest_jitter_deg);
        }
    };
    int second_passes = 0;
    for (double margin : {0.0, 0.5, 0.9, 0.98, 0.995}) {
        CAPTURE(margin);
        tracker::eval::PredictionEvaluator ev(predictors, params, margin);
        for (const auto* t : ptrs) ev.add(*t);
        if (ev.exact()) {
            same(ev.results());
            continue;
        }
        ++second_passes;
        tracker::eval::PredictionEvaluator again(predictors, params, margin, ev.p99Floors());
        for (const auto* t : ptrs) again.add(*t);
        REQUIRE(again.exact());
        same(again.results());
    }
    CHECK(second_passes > 0);  // the fallback was exercised, not only the easy case
}

TEST_CASE("a track's column samples give back what was pushed", "[app][eval]") {
    tracker::eval::OrientationSamples s;
    for (int i = 0; i < 5; ++i) {
        tracker::eval::OrientationSample o;
        o.t_s = 0.1 * i + 1e-13;
        o.world_from_head = tracker::quatFromAxisAngle(Eigen::Vector3d::UnitZ(), 0.3 * i);
        o.omega_head = Eigen::Vector3d(i, -0.5 * i, 1e-9 * i);
        o.movement = i % 2 == 0;
        s.push_back(o);
    }
    REQUIRE(s.size() == 5);
    for (std::size_t i = 0; i < s.size(); ++i) {
        const tracker::eval::OrientationSample o = s[i];
        CHECK(o.t_s == 0.1 * static_cast<double>(i) + 1e-13);
        CHECK(o.world_from_head.coeffs() ==
              tracker::quatFromAxisAngle(Eigen::Vector3d::UnitZ(), 0.3 * static_cast<double>(i)).coeffs());
        CHECK(o.omega_head == Eigen::Vector3d(double(i), -0.5 * double(i), 1e-9 * double(i)));
        CHECK(o.movement == (i % 2 == 0));
    }
    CHECK(s.front().t_s == s[0].t_s);
    CHECK(s.back().t_s == s[4].t_s);
}
