// `riftlab sim`: writes a simulated DK1 log (1 kHz, sensor errors on) with ground-truth columns; app/cli/cmd_sim.cpp
// declares the options.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "tracker/sim/head_motion.hpp"

namespace riftlab::app {

// `--gap T:D`: no samples are written from T for D seconds (an unplug and replug: the sensors and the head go on,
// the samples of [T, T + D) are missing from the log).
struct SimGap {
    double start_s = 0.0;   // s, T >= 0
    double length_s = 0.0;  // s, D > 0
    bool covers(double t_s) const { return t_s >= start_s && t_s < start_s + length_s; }
};

// One T:D (both finite, T >= 0, D > 0); kInvalidArgument quoting the text otherwise.
Expected<SimGap> parseSimGap(std::string_view text);
// Every --gap, sorted by start; kInvalidArgument for a bad one, one that does not end before the run does
// (seconds) or two that overlap.
Expected<std::vector<SimGap>> parseSimGaps(const std::vector<std::string>& texts, double seconds);

struct SimOptions {
    std::string scenario = "look_around";
    // --trajectory FILE: a recorded head orientation (t_s,qw,qx,qy,qz, tracker/sim/trajectory.hpp) instead of a
    // scenario; the run lasts the trace's length unless --seconds (no longer than the trace) is given.
    std::string trajectory;
    double seconds = 60.0;
    bool seconds_given = false;  // --seconds was on the command line
    std::uint64_t seed = 1;
    std::string out;
    bool list = false;
    bool ideal = false;
    bool magnet = false;
    std::optional<double> start_heading_deg;
    std::vector<std::string> gaps;  // --gap T:D, repeatable (parseSimGaps)
};

// The motion of `sim --trajectory PATH`: the file read, checked and interpolated (tracker/sim/trajectory.hpp),
// turned by start_heading_rad about +Y. kNotFound / kIo when it cannot be read, kParse naming the line otherwise.
Expected<tracker::sim::HeadMotion> trajectoryMotion(const std::string& path, double start_heading_rad);

// Writes the log (or lists the scenarios), messages on stderr; returns the exit code.
int runSim(const SimOptions& o);

}  // namespace riftlab::app
