// LiveComparison: every predictor on the tracker's samples. With the simulated head, the selected predictor's errors
// are the demo's (the loop of app/demo/demo_session.cpp: predict at the frame's target, score once the newest sample
// passes it), to the last bit; on a turning head no prediction is worse than constant velocity.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <vector>

#include "app/config/config.hpp"
#include "app/sources/sim_source.hpp"
#include "app/ui/live_comparison.hpp"
#include "tracker/math.hpp"
#include "tracker/tracker.hpp"
#include "tracker/units.hpp"

using namespace riftlab;
using namespace riftlab::app;

namespace {

struct DemoRow {
    double target_t_s = 0.0;
    Eigen::Quaterniond predicted;
    double error_deg = std::nan("");
};

}  // namespace

TEST_CASE("live comparison: the selected predictor's errors are the demo's; none is worse than velocity",
          "[app][ui][comparison]") {
    auto sim = SimSource::create("look_around", 12.0, 3);
    REQUIRE(sim.ok());
    AppConfig config;
    config.prediction.kind = GENERATE(tracker::PredictorKind::kAdaptive, tracker::PredictorKind::kConstantVelocity);
    tracker::Tracker tracker(trackerParams(config));
    ui::LiveComparison comparison(config.prediction, 5.0);
    std::vector<tracker::ImuSample> buffer;
    std::vector<DemoRow> rows;
    std::deque<std::size_t> pending;
    std::vector<double> demo_errors, comparison_errors;
    const double period_s = 1.0 / 60.0, horizon_s = 0.040;
    for (int k = 0; k < 600; ++k) {
        const double now_s = 0.1 + k * period_s;
        buffer.clear();
        sim->read(now_s, buffer);
        for (const auto& s : buffer) tracker.addSample(s);
        const double newest = tracker.diagnostics().newest_t_s;
        // The demo's scoring (cmd_demo.cpp, drain).
        while (!pending.empty() && rows[pending.front()].target_t_s <= newest) {
            DemoRow& r = rows[pending.front()];
            r.error_deg = tracker::angleBetween(r.predicted, tracker.predict(r.target_t_s).world_from_head) * kRadToDeg;
            demo_errors.push_back(r.error_deg);
            pending.pop_front();
        }
        const long scored_before = comparison.predictors()[comparison.selected()].scored;
        const double target = newest + horizon_s;
        comparison.update(tracker, target);
        const auto& sel = comparison.predictors()[comparison.selected()];
        if (sel.scored > scored_before) comparison_errors.push_back(sel.last_error_deg);
        // The demo's prediction (the left eye's pose query, fixed horizon).
        rows.push_back({target, tracker.headPose(target).orientation.world_from_head});
        pending.push_back(rows.size() - 1);
    }
    CHECK(comparison.predictors()[comparison.selected()].kind == config.prediction.kind);
    REQUIRE(demo_errors.size() > 500);
    // One score per frame in both (the frame's target is passed in the next frame): the same numbers.
    REQUIRE(comparison_errors.size() == demo_errors.size());
    for (std::size_t i = 0; i < demo_errors.size(); ++i) {
        INFO("frame " << i);
        CHECK(comparison_errors[i] == demo_errors[i]);
    }
    double demo_mean = 0.0;
    for (double e : demo_errors) demo_mean += e;
    demo_mean /= static_cast<double>(demo_errors.size());
    CHECK(comparison.predictors()[comparison.selected()].meanDeg() == Approx(demo_mean).epsilon(1e-12));

    const auto& none = comparison.predictors()[0];
    const auto& velocity = comparison.predictors()[1];
    REQUIRE(none.kind == tracker::PredictorKind::kNone);
    REQUIRE(velocity.kind == tracker::PredictorKind::kConstantVelocity);
    INFO("none mean " << none.meanDeg() << " deg, velocity mean " << velocity.meanDeg() << " deg");
    CHECK(none.scored == velocity.scored);
    CHECK(none.meanDeg() > 1.5 * velocity.meanDeg());
    CHECK(velocity.meanDeg() > 0.0);
}

TEST_CASE("live comparison: a tracker reset (replay seek back) starts over; a recenter drops the pending",
          "[app][ui][comparison]") {
    auto sim = SimSource::create("look_around", 4.0, 5);
    REQUIRE(sim.ok());
    AppConfig config;
    tracker::Tracker tracker(trackerParams(config));
    ui::LiveComparison comparison(config.prediction);
    std::vector<tracker::ImuSample> buffer;
    for (int k = 0; k < 60; ++k) {
        buffer.clear();
        sim->read(0.1 + k / 60.0, buffer);
        for (const auto& s : buffer) tracker.addSample(s);
        comparison.update(tracker, tracker.diagnostics().newest_t_s + 0.03);
    }
    CHECK(comparison.predictors()[0].scored > 50);
    CHECK(comparison.pending() == 2);  // 30 ms ahead: this frame's and the last one's targets
    {  // a jump of 1 s in one update (a replay seek forward): the pending are dropped, not scored
        const long scored = comparison.predictors()[0].scored;
        buffer.clear();
        sim->read(2.1, buffer);
        for (const auto& s : buffer) tracker.addSample(s);
        comparison.update(tracker, std::nan(""));
        CHECK(comparison.pending() == 0);
        CHECK(comparison.predictors()[0].scored == scored);
        comparison.update(tracker, tracker.diagnostics().newest_t_s + 0.03);
    }
    tracker.recenter();
    CHECK(comparison.pending() == 1);
    comparison.update(tracker, std::nan(""));  // no new sample: the recenter alone
    CHECK(comparison.pending() == 0);
    // Replayed from the start: time goes back.
    tracker.reset();
    auto again = SimSource::create("look_around", 4.0, 5);
    REQUIRE(again.ok());
    buffer.clear();
    again->read(0.2, buffer);
    for (const auto& s : buffer) tracker.addSample(s);
    comparison.update(tracker, tracker.diagnostics().newest_t_s + 0.03);
    CHECK(comparison.predictors()[0].scored == 0);
    CHECK(comparison.pending() == 1);
}

// Hidden (run with "[.bench]"): what the comparison costs per frame and what a seek back costs on a 10-minute log
// (the tracker fed the log from its start). Prints figures; checks nothing about time.
TEST_CASE("live comparison and replay seek: cost figures", "[.bench]") {
    auto sim = SimSource::create("look_around", 600.0, 7);
    REQUIRE(sim.ok());
    std::vector<tracker::ImuSample> all;
    sim->read(601.0, all);
    REQUIRE(all.size() > 500000);
    AppConfig config;
    tracker::Tracker tracker(trackerParams(config));
    ui::LiveComparison comparison(config.prediction);
    using clock = std::chrono::steady_clock;
    double cmp_s = 0.0, feed_s = 0.0;
    long frames = 0;
    std::size_t next = 0;
    for (double now_s = 0.1; next < all.size(); now_s += 1.0 / 60.0, ++frames) {
        const auto t0 = clock::now();
        while (next < all.size() && all[next].t_s <= now_s) tracker.addSample(all[next++]);
        const auto t1 = clock::now();
        comparison.update(tracker, tracker.diagnostics().newest_t_s + 0.040);
        const auto t2 = clock::now();
        feed_s += std::chrono::duration<double>(t1 - t0).count();
        cmp_s += std::chrono::duration<double>(t2 - t1).count();
    }
    std::printf("live_comparison_us_per_frame=%.2f (4 predictors, %ld frames at 60 Hz over %zu samples at 1 kHz)\n",
                1e6 * cmp_s / static_cast<double>(frames), frames, all.size());
    std::printf("tracker_feed_us_per_frame=%.2f\n", 1e6 * feed_s / static_cast<double>(frames));
    tracker.reset();
    const auto t0 = clock::now();
    for (const auto& s : all) tracker.addSample(s);
    const auto t1 = clock::now();
    comparison.update(tracker, tracker.diagnostics().newest_t_s + 0.040);
    const auto t2 = clock::now();
    std::printf("seek_back_to_end_of_10min_log_s=%.3f (tracker), comparison catch-up %.4f s\n",
                std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
}
