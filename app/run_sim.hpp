// `riftlab sim`: writes a simulated DK1 log (1 kHz, sensor errors on) with ground-truth columns; app/cmd_sim.cpp
// declares the options.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace riftlab::app {

struct SimOptions {
    std::string scenario = "look_around";
    double seconds = 60.0;
    std::uint64_t seed = 1;
    std::string out;
    bool list = false;
    bool ideal = false;
    bool magnet = false;
    std::optional<double> start_heading_deg;
};

// Writes the log (or lists the scenarios), messages on stderr; returns the exit code.
int runSim(const SimOptions& o);

}  // namespace riftlab::app
