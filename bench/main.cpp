#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "app/common/atomic_file.hpp"
#include "bench/bench.hpp"

namespace riftlab::bench {

std::string defaultBroadDir() { return RIFTLAB_BROAD_DIR; }

}  // namespace riftlab::bench

int main(int argc, char** argv) {
    using namespace riftlab::bench;
    const Benchmark benchmarks[] = {
        {"fusion", "ns per 9D filter update over the BROAD files [FILES...]", benchFusion},
        {"prediction", "riftlab eval prediction cost per predictor over a 10-minute 1 kHz log", benchPrediction},
        {"device", "report-to-tracker latency through the hidapi emulator", benchDevice},
        {"render", "headless OSMesa stereo frame time at 1280x800", benchRender},
        {"windows", "the demo's HMD window frame time alone and with the desktop window (two monitors)", benchWindows},
        {"io", "IMU log read cost per line and per MB, plain and gzip, beside inflate only [FILES...]", benchIo},
        {"soak", "24 h of simulated 1 kHz data through tracker and predictor [--hours H]", benchSoak},
    };
    if (argc < 2 || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help")) {
        std::cout << "usage: riftlab-bench BENCHMARK [ARGS...]\n\nbenchmarks:\n";
        for (const Benchmark& b : benchmarks) std::cout << "  " << b.name << "\t" << b.help << "\n";
        return argc < 2 ? 2 : 0;
    }
    for (const Benchmark& b : benchmarks) {
        if (std::strcmp(argv[1], b.name) == 0) {
            return riftlab::app::finishStdout(b.run(std::vector<std::string>(argv + 2, argv + argc)), "riftlab-bench");
        }
    }
    std::cerr << "riftlab-bench: unknown benchmark '" << argv[1] << "' (see --help)\n";
    return 2;
}
