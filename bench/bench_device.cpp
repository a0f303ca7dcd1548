// riftlab-bench device [--seconds S] [--rate 1000|500]: report-to-tracker latency through the DK1 emulator in real
// time. The emulated bus follows the steady clock; the device thread reads reports through the emulated hidapi calls
// and decodes them; a consumer thread waits on the queue and feeds each sample to the tracker (Fusion). Latency =
// steady-clock time after Fusion::update minus the report's arrival time (when hid_read returned it).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/sources/device_source.hpp"
#include "bench/bench.hpp"
#include "tracker/fusion/fusion.hpp"

namespace riftlab::bench {

int benchDevice(const std::vector<std::string>& args) {
    double seconds = 10.0;
    int rate = 1000;
    for (std::size_t i = 0; i + 1 < args.size(); i += 2) {
        if (args[i] == "--seconds")
            seconds = std::atof(args[i + 1].c_str());
        else if (args[i] == "--rate")
            rate = std::atoi(args[i + 1].c_str());
        else {
            std::fprintf(stderr, "riftlab-bench device: unknown option %s\n", args[i].c_str());
            return 2;
        }
    }
    if (args.size() % 2 != 0 || !(seconds > 0.0) || (rate != 1000 && rate != 500)) {
        std::fprintf(stderr, "usage: riftlab-bench device [--seconds S] [--rate 1000|500]\n");
        return 2;
    }
    tracker::hid::DeviceParams dp;
    dp.report_rate_hz = rate;
    auto src = app::DeviceSource::openEmulatorScenario("look_around", seconds + 5.0, 1, true, dp);
    if (!src) {
        std::fprintf(stderr, "riftlab-bench device: %s\n", src.error().message.c_str());
        return 1;
    }
    app::DeviceSource& dev = **src;
    tracker::Fusion fusion;
    std::vector<tracker::dk1::Dk1Sample> batch;
    std::vector<double> report_latency_ms;  // per report: arrival to its last sample in the tracker
    std::vector<double> sample_age_ms;      // per sample: host_t_s (clock filter) to in the tracker
    report_latency_ms.reserve(static_cast<std::size_t>(seconds * rate * 1.1));
    const double start = dev.nowS();
    long samples = 0;
    while (dev.nowS() - start < seconds) {
        if (!dev.device().waitForSamples(0.1)) continue;
        batch.clear();
        dev.readDetailed(0.0, batch);
        double last_arrival = -1.0;
        for (std::size_t i = 0; i < batch.size(); ++i) {
            fusion.update(batch[i].sample);
            ++samples;
            const bool last_of_report = i + 1 == batch.size() || batch[i + 1].arrival_host_s != batch[i].arrival_host_s;
            if (last_of_report) {
                const double now = dev.nowS();  // the same (emulated = steady) clock as the arrival times
                report_latency_ms.push_back((now - batch[i].arrival_host_s) * 1e3);
                sample_age_ms.push_back((now - batch[i].sample.host_t_s) * 1e3);
                last_arrival = batch[i].arrival_host_s;
            }
        }
        (void)last_arrival;
    }
    const auto c = dev.device().counters();
    if (report_latency_ms.empty()) {
        std::fprintf(stderr, "riftlab-bench device: no reports arrived\n");
        return 1;
    }
    auto pct = [](std::vector<double> v, double p) {
        std::sort(v.begin(), v.end());
        return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(p * (v.size() - 1) + 0.5)))];
    };
    std::printf(
        "DK1 emulator in real time, %d Hz reports, %.1f s: %ld reports measured, %ld samples, lost %ld, "
        "queue overruns %ld\n",
        rate, seconds, static_cast<long>(report_latency_ms.size()), samples, static_cast<long>(c.lost_samples),
        static_cast<long>(c.queue_overruns));
    std::printf("report arrival -> samples in the tracker: median %.4f ms, p90 %.4f ms, p99 %.4f ms, max %.4f ms\n",
                pct(report_latency_ms, 0.5), pct(report_latency_ms, 0.9), pct(report_latency_ms, 0.99),
                pct(report_latency_ms, 1.0));
    std::printf("sample host time (clock filter) -> in the tracker: median %.4f ms\n", pct(sample_age_ms, 0.5));
    std::printf("reports=%ld\n", static_cast<long>(report_latency_ms.size()));
    std::printf("lost_samples=%ld\n", static_cast<long>(c.lost_samples));
    std::printf("report_to_tracker_ms_p99=%.4f\n", pct(report_latency_ms, 0.99));
    std::printf("report_to_tracker_ms_median=%.4f\n", pct(report_latency_ms, 0.5));
    return 0;
}

}  // namespace riftlab::bench
