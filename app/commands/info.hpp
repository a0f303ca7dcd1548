// `riftlab info`: what the DK1 (or the emulator) reports and the optics derived from it, the hidraw node(s) and
// whether this user can open them, the monitors; app/cli/cmd_info.cpp declares the options.
#pragma once

#include <string>

namespace riftlab::app {

struct InfoOptions {
    std::string source = "device";  // device | emulator
    int rate_hz = 1000;             // report rate asked for in the open sequence (1000 or 500)
    std::string hmd_monitor;        // say which monitor this name or index is, as riftlab demo does
};

// Prints on stdout, errors on stderr; returns the exit code (1: no DK1 this user can open, or the open failed).
int runInfo(const InfoOptions& o);

}  // namespace riftlab::app
