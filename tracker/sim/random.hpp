// Seeded random numbers for the simulator, identical on every platform: std::mt19937_64 (its output sequence is
// fixed by the standard) with the distributions implemented here (std:: distributions are not portable bit for bit).
#pragma once

#include <cstdint>
#include <random>

namespace riftlab::tracker::sim {

class Rng {
public:
    explicit Rng(std::uint64_t seed) : engine_(seed) {}
    // Uniform in [0, 1) with 53 random bits.
    double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
    // Standard normal by the Box-Muller transform (both values used; the second is cached).
    double gaussian();
    double gaussian(double sigma) { return sigma * gaussian(); }
    std::uint64_t bits() { return engine_(); }

private:
    std::mt19937_64 engine_;
    double cached_ = 0.0;
    bool has_cached_ = false;
};

}  // namespace riftlab::tracker::sim
