// --source parsing and construction: auto | device | emulator | sim:SCENARIO | replay:FILE | raw:FILE, built from
// the SampleSource implementations next to this file. `auto` uses a connected Rift, otherwise the built-in simulated
// head on the DK1 emulator, and says which on the first line it returns.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "app/sources/sample_source.hpp"
#include "base/expected.hpp"

namespace riftlab::app {

enum class SourceKind {
    kAuto,      // a connected Rift, else the simulated head on the emulator
    kDevice,    // a DK1 over hidapi; an error when none is connected
    kEmulator,  // the DK1 emulator fed by the simulated head, through the same decode path as a device
    kSim,       // the simulated head directly (sim:SCENARIO; plain `sim` uses the default scenario)
    kReplay,    // a log in the riftlab CSV or BROAD format (replay:FILE)
    kRaw,       // raw HID reports recorded with `riftlab record --raw` (raw:FILE), through the decoder
};

struct SourceSpec {
    SourceKind kind = SourceKind::kAuto;
    std::string arg;  // scenario (kSim, kEmulator: optional) or file (kReplay, kRaw); empty otherwise
};

// Parses the --source text. Errors say what is accepted.
Expected<SourceSpec> parseSourceSpec(std::string_view text);
std::string toString(const SourceSpec& spec);  // the text parseSourceSpec reads back

struct SourceOptions {
    std::string default_scenario = "look_around";  // simulated head when none is named
    std::uint64_t seed = 1;                        // seed of the simulated head and sensors
    double sim_seconds = 600.0;                    // s, length of a simulated run (the source then finishes)
    bool realtime = false;  // emulator: stream at wall-clock pace (a window) instead of stepped by now_s (headless)
};

struct OpenedSource {
    std::unique_ptr<SampleSource> source;
    std::string first_line;  // "source: ..." for the user: what is read and why (auto says whether it fell back)
};

// Builds the source. Device errors (no Rift, permission denied, busy) are returned for `device`; for `auto` they
// lead to the emulator, and the first line says why.
Expected<OpenedSource> openSource(const SourceSpec& spec, const SourceOptions& options);

}  // namespace riftlab::app
