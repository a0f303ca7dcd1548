#include "app/sources/source_factory.hpp"

#include <filesystem>

namespace riftlab::app {

namespace {

const char* kSourceHelp =
    "use one of: auto, device, emulator, emulator:SCENARIO, sim, sim:SCENARIO, replay:FILE, raw:FILE";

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
    (void)options;
    return makeError(ErrorCode::kUnsupported, "source '" + toString(spec) + "' is not built yet");
}

}  // namespace riftlab::app
