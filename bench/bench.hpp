// riftlab-bench: one executable, one subcommand per benchmark (Release builds). Each benchmark prints its figures
// and ends with `name=value` lines that scripts can read.
#pragma once

#include <string>
#include <vector>

namespace riftlab::bench {

struct Benchmark {
    const char* name;
    const char* help;
    int (*run)(const std::vector<std::string>& args);  // returns the process exit code
};

// Default folder of the BROAD recordings (compile-time RIFTLAB_BROAD_DIR).
std::string defaultBroadDir();

int benchFusion(const std::vector<std::string>& args);
int benchPrediction(const std::vector<std::string>& args);
int benchDevice(const std::vector<std::string>& args);
int benchRender(const std::vector<std::string>& args);
int benchWindows(const std::vector<std::string>& args);  // under scripts/x-two-monitors.sh
int benchSoak(const std::vector<std::string>& args);
int benchIo(const std::vector<std::string>& args);

}  // namespace riftlab::bench
