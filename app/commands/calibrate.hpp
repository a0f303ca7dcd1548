// `riftlab calibrate`: the magnetometer calibration (paper sec. 6) from a source or a whole log, stored in the
// config file; app/cli/cmd_calibrate.cpp declares the options.
#pragma once

#include <cstdint>
#include <string>

namespace riftlab::app {

struct CalibrateOptions {
    std::string source = "auto";
    std::string log;
    double seconds = 60.0;
    bool seconds_given = false;  // with --log and no --seconds: the whole log
    std::string config_path;
    bool dry_run = false;
    std::uint64_t seed = 1;
    bool quiet = false;
};

// Collects, fits, prints and stores the calibration, messages on stderr; returns the exit code.
int runCalibrate(const CalibrateOptions& o);

}  // namespace riftlab::app
