#include "app/sources/source_factory.hpp"

#include <filesystem>

#include "app/sources/device_source.hpp"
#include "app/sources/replay_source.hpp"
#include "app/sources/sim_source.hpp"
#include "tracker/sim/head_motion.hpp"

namespace riftlab::app {

namespace {

const char* kSourceHelp =
    "use one of: auto, device, emulator, emulator:SCENARIO, sim, sim:SCENARIO, replay:FILE, raw:FILE";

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
        case SourceKind::kAuto:
            return "auto";
        case SourceKind::kDevice:
            return "device";
        case SourceKind::kEmulator:
            return spec.arg.empty() ? "emulator" : "emulator:" + spec.arg;
        case SourceKind::kSim:
            return spec.arg.empty() ? "sim" : "sim:" + spec.arg;
        case SourceKind::kReplay:
            return "replay:" + spec.arg;
        case SourceKind::kRaw:
            return "raw:" + spec.arg;
    }
    return "?";
}

namespace {

template <typename T>
Expected<OpenedSource> opened(Expected<std::unique_ptr<T>> source, const std::string& prefix = "source: ") {
    if (!source) return source.error();
    OpenedSource out;
    out.source = std::move(*source);
    out.first_line = prefix + out.source->description();
    return out;
}

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

Expected<OpenedSource> openSource(const SourceSpec& spec, const SourceOptions& options) {
    const std::string scenario = spec.arg.empty() ? options.default_scenario : spec.arg;
    switch (spec.kind) {
        case SourceKind::kSim:
            return openSim(scenario, options);
        case SourceKind::kReplay:
            return opened(ReplaySource::open(spec.arg));
        case SourceKind::kRaw:
            return opened(RawReplaySource::open(spec.arg));
        case SourceKind::kDevice:
            return opened(DeviceSource::openDevice());
        case SourceKind::kEmulator:
            return opened(
                DeviceSource::openEmulatorScenario(scenario, options.sim_seconds, options.seed, options.realtime));
        case SourceKind::kAuto: {
            Expected<std::unique_ptr<DeviceSource>> device = DeviceSource::openDevice();
            if (device) return opened(std::move(device), "source: Rift found: ");
            // No Rift (or one we may not open): the simulated head on the emulator, and the first line says why.
            const Error why = device.error();
            Expected<OpenedSource> emu = opened(
                DeviceSource::openEmulatorScenario(scenario, options.sim_seconds, options.seed, options.realtime));
            if (!emu) return emu;
            const std::string reason = why.code == ErrorCode::kNotFound
                                           ? "no Rift found"
                                           : "the Rift cannot be used: " + firstLine(why.message);
            emu->first_line = "source: " + reason + ", using the simulated head '" + scenario +
                              "' on the DK1 emulator (" + emu->source->description() + ")";
            if (why.code != ErrorCode::kNotFound) emu->first_line += "\n" + why.message;
            return emu;
        }
    }
    return makeError(ErrorCode::kInternal, "unknown source kind");
}

}  // namespace riftlab::app
