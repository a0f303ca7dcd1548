#include <iostream>

#include "bench/bench.hpp"

namespace riftlab::bench {

int benchFusion(const std::vector<std::string>&) {
    std::cerr << "riftlab-bench fusion: not built yet\n";
    return 1;
}

}  // namespace riftlab::bench
