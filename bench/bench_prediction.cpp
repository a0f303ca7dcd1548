// riftlab-bench prediction: cost of the prediction evaluation (the tuning UI re-runs it while a slider moves) over a
// 10-minute 1 kHz simulated log: the filter once, then each predictor alone and all four together at the default
// horizons (20, 40, 60, 100 ms). Ends with eval_prediction_10min_s=<seconds for all four>.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

#include "app/eval/parallel_eval.hpp"
#include "bench/bench.hpp"
#include "tracker/eval/prediction_eval.hpp"
#include "tracker/sim/imu_model.hpp"

namespace riftlab::bench {

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// CPU time of this process (all its threads), s: what the run costs, whatever the machine's load.
double cpuNow() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

int benchPrediction(const std::vector<std::string>& args) {
    using namespace riftlab::tracker;
    double seconds = 600.0;
    std::string scenario = "look_around";
    int repeats = 3;
    for (std::size_t i = 0; i + 1 < args.size(); i += 2) {
        if (args[i] == "--seconds")
            seconds = std::stod(args[i + 1]);
        else if (args[i] == "--scenario")
            scenario = args[i + 1];
        else if (args[i] == "--repeats")
            repeats = std::stoi(args[i + 1]);
        else {
            std::cerr << "riftlab-bench prediction: options --seconds S --scenario NAME --repeats N\n";
            return 2;
        }
    }
    auto motion = sim::makeScenario(scenario, seconds, 1);
    if (!motion) {
        std::cerr << "riftlab-bench prediction: " << motion.error().message << "\n";
        return 2;
    }
    auto t0 = std::chrono::steady_clock::now();
    sim::SimulatedImu imu(std::move(*motion), sim::ImuModelParams{}, 1);
    const long n = static_cast<long>(seconds / imu.periodS());
    std::vector<ImuSample> samples;
    samples.reserve(static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i) samples.push_back(imu.next());
    const double sim_s = secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    const eval::OrientationTrack track = eval::runFilter(scenario, samples, FusionParams{});
    const double filter_s = secondsSince(t0);
    std::printf("log: %s, %.0f s at 1 kHz = %ld samples (simulated in %.3f s, filtered once in %.3f s)\n",
                scenario.c_str(), seconds, n, sim_s, filter_s);

    const eval::PredictionEvalParams ep;  // horizons 20, 40, 60, 100 ms
    const auto all = eval::defaultPredictorSet();
    std::vector<double> per(all.size(), 1e30), per_cpu(all.size(), 1e30);
    double both = 1e30, both_cpu = 1e30;
    for (int r = 0; r < repeats; ++r) {
        for (std::size_t k = 0; k < all.size(); ++k) {
            t0 = std::chrono::steady_clock::now();
            const double c0 = cpuNow();
            const auto res = eval::evaluatePrediction({&track}, {all[k]}, ep);
            per_cpu[k] = std::min(per_cpu[k], cpuNow() - c0);
            per[k] = std::min(per[k], secondsSince(t0));
            if (res.empty()) return 1;
        }
        t0 = std::chrono::steady_clock::now();
        const double c0 = cpuNow();
        const auto res = app::evaluatePredictionParallel({&track}, all, ep);  // as riftlab eval prediction
        both_cpu = std::min(both_cpu, cpuNow() - c0);
        both = std::min(both, secondsSince(t0));
        if (r == 0) {
            for (const auto& x : res) {
                std::printf("  %-12s %3.0f ms  mean %.4f  p99 %.4f  worst %.4f  jitter %.5f deg\n", x.predictor.c_str(),
                            x.horizon_s * 1e3, x.mean_deg, x.p99_deg, x.worst_deg, x.rest_jitter_deg);
            }
        }
    }
    std::printf("best of %d runs, 4 horizons each (wall clock; CPU time of the process in brackets):\n", repeats);
    for (std::size_t k = 0; k < all.size(); ++k) {
        std::printf("  %-12s %.3f s [%.3f s]  %.0f ns/sample [%.0f]\n", all[k].name.c_str(), per[k], per_cpu[k],
                    per[k] / static_cast<double>(n) * 1e9, per_cpu[k] / static_cast<double>(n) * 1e9);
    }
    std::printf("  all four     %.3f s [%.3f s]  %.0f ns/sample [%.0f]\n", both, both_cpu,
                both / static_cast<double>(n) * 1e9, both_cpu / static_cast<double>(n) * 1e9);
    for (std::size_t k = 0; k < all.size(); ++k) {
        std::printf("eval_prediction_%s_ns_per_sample=%.1f\n", all[k].name.c_str(),
                    per[k] / static_cast<double>(n) * 1e9);
        std::printf("eval_prediction_%s_cpu_ns_per_sample=%.1f\n", all[k].name.c_str(),
                    per_cpu[k] / static_cast<double>(n) * 1e9);
    }
    std::printf("eval_prediction_10min_cpu_s=%.4f\n", both_cpu * 600.0 / seconds);
    std::printf("filter_once_10min_s=%.4f\n", filter_s * 600.0 / seconds);
    std::printf("eval_prediction_10min_s=%.4f\n", both * 600.0 / seconds);
    return 0;
}

}  // namespace riftlab::bench
