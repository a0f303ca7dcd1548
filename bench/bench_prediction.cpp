#include <iostream>

#include "bench/bench.hpp"

namespace riftlab::bench {

int benchPrediction(const std::vector<std::string>&) {
    std::cerr << "riftlab-bench prediction: not built yet\n";
    return 1;
}

}  // namespace riftlab::bench
