#include "app/demo/replay_setup.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "app/ui/replay_panel.hpp"

namespace riftlab::app::demo {

namespace {

void runReplayBench(ui::ReplayPanel& replay, const AppConfig& config, int steps) {
    std::vector<double> times;
    AppConfig c = config;
    for (int i = 0; i < steps; ++i) {
        c.horizon.fixed_ms = 10.0 + 90.0 * i / std::max(1, steps - 1);
        auto t = replay.evaluate(c);
        if (!t) break;
        times.push_back(*t);
        std::printf("replay: horizon %5.1f ms -> re-evaluated in %.3f s\n", c.horizon.fixed_ms, *t);
    }
    std::sort(times.begin(), times.end());
    if (!times.empty()) {
        std::printf("replay_eval_s_median=%.4f\nreplay_eval_s_max=%.4f\n", times[times.size() / 2], times.back());
    }
    (void)replay.evaluate(config);
}

}  // namespace

Expected<void> loadReplay(ui::ReplayPanel& replay, const std::string& path, const AppConfig& config, int bench_steps) {
    if (auto ok = replay.load(path, config); !ok) return ok.error();
    replay.setEvaluator(ui::makeReplayEvaluator(replay.track()));
    auto s = replay.evaluate(config);
    if (!s) return s.error();
    std::printf("replay: whole-log evaluation of %zu samples (%.1f s of log) took %.3f s\n",
                replay.log().records.size(), replay.durationS(), *s);
    for (const ui::ReplayEvalRow& r : replay.rows()) {
        std::printf("  %-12s horizon %5.1f ms  mean %.4f deg  p99 %.4f deg  worst %.4f deg\n", r.predictor.c_str(),
                    r.horizon_ms, r.mean_deg, r.p99_deg, r.worst_deg);
    }
    if (bench_steps > 0) runReplayBench(replay, config, bench_steps);
    return {};
}

}  // namespace riftlab::app::demo
