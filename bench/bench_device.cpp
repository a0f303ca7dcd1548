#include <iostream>

#include "bench/bench.hpp"

namespace riftlab::bench {

int benchDevice(const std::vector<std::string>&) {
    std::cerr << "riftlab-bench device: not built yet\n";
    return 1;
}

}  // namespace riftlab::bench
