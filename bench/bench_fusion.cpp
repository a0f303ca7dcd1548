// riftlab-bench fusion [FILES...]: cost of one full 9D (and 6D) Fusion update over the BROAD recordings. The files
// are parsed first; only the filter is timed, single-threaded, as the median over several passes.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "bench/bench.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/log/log_reader.hpp"

namespace riftlab::bench {

namespace {

// CPU time of this thread, ns: on a shared, loaded machine wall time also counts the time other processes run.
double threadCpuNs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

struct PassTime {
    double cpu_ns = 0.0;
    double wall_ns = 0.0;
};

PassTime pass(const std::vector<tracker::ImuSample>& samples, const tracker::FusionParams& params, double& sink) {
    tracker::Fusion f(params);
    const double c0 = threadCpuNs();
    const auto t0 = std::chrono::steady_clock::now();
    for (const tracker::ImuSample& s : samples) f.update(s);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = threadCpuNs();
    sink += f.worldFromImu().w();  // keeps the loop observable
    return {c1 - c0, std::chrono::duration<double, std::nano>(t1 - t0).count()};
}

}  // namespace

int benchFusion(const std::vector<std::string>& args) {
    std::vector<std::string> files = args;
    if (files.empty()) {
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(defaultBroadDir(), ec)) {
            if (e.path().string().ends_with(".csv.gz")) files.push_back(e.path().string());
        }
        std::sort(files.begin(), files.end());
        if (files.empty()) {
            std::cerr << "riftlab-bench fusion: no *.csv.gz in " << defaultBroadDir() << " (pass FILES...)\n";
            return 1;
        }
    }
    std::vector<std::vector<tracker::ImuSample>> logs;
    std::size_t total = 0;
    const auto p0 = std::chrono::steady_clock::now();
    for (const std::string& path : files) {
        auto log = tracker::log::readImuLog(path);
        if (!log) {
            std::cerr << "riftlab-bench fusion: " << log.error().message << "\n";
            return 1;
        }
        std::vector<tracker::ImuSample> s;
        s.reserve(log->records.size());
        for (const auto& r : log->records) s.push_back(r.sample);
        total += s.size();
        logs.push_back(std::move(s));
    }
    const double parse_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - p0).count();

    constexpr int kPasses = 7;
    tracker::FusionParams p9;
    tracker::FusionParams p6;
    p6.mag_enabled = false;
    double sink = 0.0;
    // Median over passes of the per-sample cost (thread CPU time; wall time alongside).
    auto median = [&](const tracker::FusionParams& p, double& wall_median) {
        std::vector<double> cpu, wall;
        for (int k = 0; k < kPasses; ++k) {
            PassTime sum;
            for (const auto& s : logs) {
                const PassTime t = pass(s, p, sink);
                sum.cpu_ns += t.cpu_ns;
                sum.wall_ns += t.wall_ns;
            }
            cpu.push_back(sum.cpu_ns / static_cast<double>(total));
            wall.push_back(sum.wall_ns / static_cast<double>(total));
        }
        std::sort(cpu.begin(), cpu.end());
        std::sort(wall.begin(), wall.end());
        wall_median = wall[wall.size() / 2];
        return cpu[cpu.size() / 2];
    };
    double wall9 = 0.0, wall6 = 0.0;
    const double ns9 = median(p9, wall9);
    const double ns6 = median(p6, wall6);
    std::printf("files: %zu, samples: %zu, parse: %.3f s wall (%.3f s per file)\n", files.size(), total, parse_s,
                parse_s / static_cast<double>(files.size()));
    std::printf(
        "9D update: %.1f ns/sample CPU (%.1f wall); 6D update: %.1f ns/sample CPU (%.1f wall); median of %d "
        "passes, single thread%s\n",
        ns9, wall9, ns6, wall6, kPasses, sink == 12345.0 ? " " : "");
    std::printf("fusion_6d_ns_per_sample=%.1f\n", ns6);
    std::printf("fusion_9d_wall_ns_per_sample=%.1f\n", wall9);
    std::printf("log_parse_s_per_file=%.3f\n", parse_s / static_cast<double>(files.size()));
    std::printf("fusion_9d_ns_per_sample=%.1f\n", ns9);
    return 0;
}

}  // namespace riftlab::bench
