// riftlab record --seconds S --out FILE [--raw [--raw-out FILE]] [--source device|emulator[:SCENARIO]|raw:FILE]:
// records DK1 samples in the riftlab log format (streaming ImuLogWriter); --raw also writes every raw input report
// with its host arrival time (tracker/hid/raw_log.hpp), which --source raw:FILE replays through the decoder.
// Only measured samples are written (averaged slots as their per-tick means); lost ticks show as gaps in t.
#include <cmath>
#include <iostream>

#include "app/commands.hpp"
#include "app/sources/device_source.hpp"
#include "tracker/hid/raw_log.hpp"
#include "tracker/log/imu_log.hpp"

namespace riftlab::app {

namespace {

struct RecordOptions {
    double seconds = 10.0;
    std::string out;
    bool raw = false;
    std::string raw_out;
    std::string source = "device";
};

int record(const RecordOptions& o) {
    tracker::log::ImuLogWriter writer;
    if (auto ok = writer.open(o.out, "gauss", tracker::log::GroundTruthFrame::kNone); !ok) {
        std::cerr << "riftlab record: " << ok.error().message << "\n";
        return kExitFailure;
    }
    auto writeSample = [&](const tracker::ImuSample& s) -> bool {
        tracker::log::LogRecord r;
        r.sample = s;
        if (auto ok = writer.append(r); !ok) {
            std::cerr << "riftlab record: " << ok.error().message << "\n";
            return false;
        }
        return true;
    };

    // raw:FILE: replay recorded reports through the decoder (the first `seconds` of them).
    if (o.source.rfind("raw:", 0) == 0) {
        if (o.raw) {
            std::cerr << "riftlab record: --raw needs a device or the emulator, not raw:FILE\n";
            return kExitUsage;
        }
        auto src = RawReplaySource::open(o.source.substr(4));
        if (!src) {
            std::cerr << "riftlab record: " << src.error().message << "\n";
            return kExitFailure;
        }
        std::vector<tracker::ImuSample> all;
        (*src)->read(std::numeric_limits<double>::infinity(), all);
        long n = 0;
        for (const auto& s : all) {
            if (s.t_s - all.front().t_s > o.seconds) break;
            if (!writeSample(s)) return kExitFailure;
            ++n;
        }
        const auto& c = (*src)->decoderCounters();
        std::cout << "recorded " << n << " samples from " << (*src)->description() << " to " << o.out << " (lost "
                  << c.lost_samples << ", rejected reports " << c.rejected_reports << ")\n";
        return writer.close() ? kExitOk : kExitFailure;
    }

    tracker::hid::DeviceParams dp;
    dp.capture_raw = o.raw;
    Expected<std::unique_ptr<DeviceSource>> src = makeError(ErrorCode::kInternal, "");
    if (o.source == "device") {
        src = DeviceSource::openDevice(dp);
    } else if (o.source == "emulator" || o.source.rfind("emulator:", 0) == 0) {
        const std::string scenario = o.source.size() > 9 ? o.source.substr(9) : "look_around";
        const tracker::hid::EmulatedBusParams bus_params;  // named: a default-argument temporary trips -Wmaybe-uninitialized
        src = DeviceSource::openEmulatorScenario(scenario, o.seconds + 1.0, 1, false, dp, bus_params);
    } else {
        std::cerr << "riftlab record: --source must be device, emulator[:SCENARIO] or raw:FILE, not '" << o.source
                  << "'\n";
        return kExitUsage;
    }
    if (!src) {
        std::cerr << "riftlab record: " << src.error().message << "\n";
        return kExitFailure;
    }
    DeviceSource& dev = **src;
    std::unique_ptr<tracker::hid::RawReportWriter> raw;
    if (o.raw) {
        auto w = tracker::hid::RawReportWriter::open(o.raw_out.empty() ? o.out + ".raw" : o.raw_out);
        if (!w) {
            std::cerr << "riftlab record: " << w.error().message << "\n";
            return kExitFailure;
        }
        raw = std::move(*w);
    }
    std::cerr << "riftlab record: " << dev.description() << ", " << o.seconds << " s to " << o.out << "\n";
    std::vector<tracker::dk1::Dk1Sample> batch;
    std::vector<tracker::hid::RawReport> raws;
    long written = 0;
    const double start = dev.nowS();
    double step_t = start;
    for (;;) {
        const double now = dev.live() ? dev.nowS() : (step_t += 0.05);
        if (now - start >= o.seconds) break;
        if (dev.live()) dev.device().waitForSamples(0.05);
        batch.clear();
        dev.readDetailed(now, batch);
        for (const auto& s : batch) {
            if (s.kind == tracker::dk1::SampleKind::kBridged) continue;  // synthetic: not recorded
            if (!writeSample(s.sample)) return kExitFailure;
            ++written;
        }
        if (raw) {
            raws.clear();
            dev.device().drainRaw(raws);
            for (const auto& r : raws) {
                if (auto ok = raw->write(r); !ok) {
                    std::cerr << "riftlab record: " << ok.error().message << "\n";
                    return kExitFailure;
                }
            }
        }
    }
    const auto c = dev.device().counters();
    std::cout << "recorded " << written << " samples (" << c.packets << " reports, lost " << c.lost_samples
              << ", reconnects " << c.reconnects << ", queue overruns " << c.queue_overruns << ") to " << o.out
              << (raw ? " and raw reports to " + (o.raw_out.empty() ? o.out + ".raw" : o.raw_out) : std::string()) << "\n";
    if (raw) {
        if (auto ok = raw->close(); !ok) {
            std::cerr << "riftlab record: " << ok.error().message << "\n";
            return kExitFailure;
        }
    }
    if (auto ok = writer.close(); !ok) {
        std::cerr << "riftlab record: " << ok.error().message << "\n";
        return kExitFailure;
    }
    return kExitOk;
}

}  // namespace

void addRecordCommand(CLI::App& app, CommandContext& ctx) {
    auto o = std::make_shared<RecordOptions>();
    CLI::App* sub = app.add_subcommand("record", "Record DK1 samples to a riftlab log (--raw: also the raw reports)");
    sub->add_option("--seconds", o->seconds, "how long to record, s")->required()->check(CLI::PositiveNumber);
    sub->add_option("--out", o->out, "log file to write (riftlab CSV)")->required();
    sub->add_flag("--raw", o->raw, "also record the raw input reports with their host arrival times");
    sub->add_option("--raw-out", o->raw_out, "file for --raw (default: OUT.raw)");
    sub->add_option("--source", o->source, "device (default), emulator[:SCENARIO] (stepped, faster than real time) "
                                           "or raw:FILE (replay raw reports through the decoder)");
    sub->callback([&ctx, o] { ctx.exit_code = record(*o); });
}

}  // namespace riftlab::app
