#include <iostream>

#include "bench/bench.hpp"

namespace riftlab::bench {

int benchSoak(const std::vector<std::string>&) {
    std::cerr << "riftlab-bench soak: not built yet\n";
    return 1;
}

}  // namespace riftlab::bench
