#include <iostream>

#include "bench/bench.hpp"

namespace riftlab::bench {

int benchRender(const std::vector<std::string>&) {
    std::cerr << "riftlab-bench render: not built yet\n";
    return 1;
}

}  // namespace riftlab::bench
