// A source of raw IMU samples at a fixed rate, as a sensor would produce them (imu frame, SI, mag in gauss).
// Implemented by the simulated head (tracker/sim) and consumed by the DK1 emulator (tracker/emulator).
#pragma once

#include "tracker/imu_sample.hpp"

namespace riftlab::tracker::sim {

class SampleGenerator {
public:
    virtual ~SampleGenerator() = default;
    // The next sample; t_s increases by periodS() each call, starting at periodS().
    virtual ImuSample next() = 0;
    virtual double periodS() const = 0;  // s; 0.001 for the DK1's 1 kHz
};

}  // namespace riftlab::tracker::sim
