#include "app/sources/source_factory.hpp"

#include <filesystem>

#include "app/sources/sim_source.hpp"
#include "tracker/log/imu_log.hpp"
#include "tracker/sim/head_motion.hpp"

namespace riftlab::app {

namespace {

const char* kSourceHelp =
    "use one of: auto, device, emulator, emulator:SCENARIO, sim, sim:SCENARIO, replay:FILE, raw:FILE";

// A log (riftlab CSV or BROAD) replayed on the caller's clock; times are rebased so the first sample is at 0.
class LogReplaySource final : public SampleSource {
public:
    LogReplaySource(tracker::log::ImuLog log, std::string path) : log_(std::move(log)), path_(std::move(path)) {
        if (!log_.records.empty()) t0_ = log_.records.front().sample.t_s;
    }
    void read(double now_s, std::vector<tracker::ImuSample>& out) override {
        while (next_ < log_.records.size() && log_.records[next_].sample.t_s - t0_ <= now_s) {
            tracker::ImuSample s = log_.records[next_].sample;
            s.t_s -= t0_;
            out.push_back(s);
            ++next_;
            ++stats_.samples;
            ++stats_.packets;
        }
    }
    bool live() const override { return false; }
    bool finished() const override { return next_ >= log_.records.size(); }
    std::string description() const override {
        const double dur = log_.records.empty() ? 0.0 : log_.records.back().sample.t_s - t0_;
        return "log " + path_ + " (" + std::to_string(log_.records.size()) + " samples, " +
               std::to_string(static_cast<int>(dur)) + " s)";
    }
    SourceStats stats() const override { return stats_; }

private:
    tracker::log::ImuLog log_;
    std::string path_;
    double t0_ = 0.0;
    std::size_t next_ = 0;
    SourceStats stats_;
};

Expected<OpenedSource> openSim(const std::string& scenario, const SourceOptions& o) {
    Expected<SimSource> sim = SimSource::create(scenario, o.sim_seconds, o.seed);
    if (!sim) {
        std::string names;
        for (const std::string& n : tracker::sim::scenarioNames()) names += (names.empty() ? "" : ", ") + n;
        return makeError(ErrorCode::kInvalidArgument,
                         "simulated head: " + sim.error().message + " (scenarios: " + names + ")");
    }
    OpenedSource out;
    out.source = std::make_unique<SimSource>(std::move(*sim));
    out.first_line = "source: " + out.source->description();
    return out;
}

}  // namespace

Expected<SourceSpec> parseSourceSpec(std::string_view text) {
    const std::size_t colon = text.find(':');
    const std::string head(text.substr(0, colon));
    const std::string arg = colon == std::string_view::npos ? std::string() : std::string(text.substr(colon + 1));
    const bool has_arg = colon != std::string_view::npos;
    auto bad = [&](const std::string& why) {
        return makeError(ErrorCode::kInvalidArgument,
                         "--source '" + std::string(text) + "': " + why + "; " + kSourceHelp);
    };
    if (head == "auto" || head == "device") {
        if (has_arg) return bad("'" + head + "' takes no argument");
        return SourceSpec{head == "auto" ? SourceKind::kAuto : SourceKind::kDevice, {}};
    }
    if (head == "emulator" || head == "sim") {
        if (has_arg && arg.empty()) return bad("the scenario name after ':' is empty");
        return SourceSpec{head == "sim" ? SourceKind::kSim : SourceKind::kEmulator, arg};
    }
    if (head == "replay" || head == "raw") {
        if (arg.empty()) return bad("'" + head + ":' needs a file name, e.g. " + head + ":run.csv");
        return SourceSpec{head == "replay" ? SourceKind::kReplay : SourceKind::kRaw, arg};
    }
    if (text.empty()) return bad("empty");
    return bad("unknown source '" + head + "'");
}

std::string toString(const SourceSpec& spec) {
    switch (spec.kind) {
        case SourceKind::kAuto: return "auto";
        case SourceKind::kDevice: return "device";
        case SourceKind::kEmulator: return spec.arg.empty() ? "emulator" : "emulator:" + spec.arg;
        case SourceKind::kSim: return spec.arg.empty() ? "sim" : "sim:" + spec.arg;
        case SourceKind::kReplay: return "replay:" + spec.arg;
        case SourceKind::kRaw: return "raw:" + spec.arg;
    }
    return "?";
}

Expected<OpenedSource> openSource(const SourceSpec& spec, const SourceOptions& options) {
    const std::string scenario = spec.arg.empty() ? options.default_scenario : spec.arg;
    switch (spec.kind) {
        case SourceKind::kSim: return openSim(scenario, options);
        case SourceKind::kReplay: {
            Expected<tracker::log::ImuLog> log = tracker::log::readImuLog(spec.arg);
            if (!log) return log.error();
            if (log->records.empty()) {
                return makeError(ErrorCode::kParse, spec.arg + ": the log holds no samples");
            }
            OpenedSource out;
            out.source = std::make_unique<LogReplaySource>(std::move(*log), spec.arg);
            out.first_line = "source: " + out.source->description();
            return out;
        }
        case SourceKind::kAuto: {
            // No DK1 reader is built into this version yet: say so, and use the simulated head.
            Expected<OpenedSource> sim = openSim(scenario, options);
            if (!sim) return sim;
            sim->first_line = "source: no Rift found (no DK1 device support in this build), using the " +
                              sim->source->description();
            return sim;
        }
        case SourceKind::kDevice:
        case SourceKind::kEmulator:
        case SourceKind::kRaw:
            return makeError(ErrorCode::kUnsupported,
                             "--source " + toString(spec) + ": not available in this build yet; use sim or replay:FILE");
    }
    return makeError(ErrorCode::kInternal, "unknown source kind");
}

}  // namespace riftlab::app
