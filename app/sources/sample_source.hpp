// Where the application's IMU samples come from: a DK1 (hidapi), the DK1 emulator, the simulated head, or a log.
// Implementations live next to this file; the app picks one from --source.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tracker/imu_sample.hpp"

namespace riftlab::app {

struct SourceStats {
    std::int64_t packets = 0;        // reports or records read
    std::int64_t samples = 0;        // samples delivered
    std::int64_t lost_samples = 0;   // samples known to be missing (gaps, drops)
    std::int64_t queue_overruns = 0; // samples dropped because the consumer was too slow
    std::int64_t reconnects = 0;
    bool connected = true;
};

class SampleSource {
public:
    virtual ~SampleSource() = default;
    // Appends the samples available up to now_s (the caller's clock, s since the source started). Live sources
    // (device, emulator) return what has arrived and ignore now_s; simulated and replayed sources return the
    // samples with t_s <= now_s, so a headless run can step time exactly.
    virtual void read(double now_s, std::vector<tracker::ImuSample>& out) = 0;
    virtual bool live() const = 0;         // true when samples arrive in real time
    virtual bool finished() const = 0;     // true when a log or simulation has no more samples
    virtual std::string description() const = 0;  // one line for the user: what is being read
    virtual SourceStats stats() const = 0;
    // The clock the source stamps its samples with, s on their timeline, when that is not the caller's: a live DK1
    // (or the real-time emulator) counts device time. Then the caller's loop should run on it. Others: -1.
    virtual double ownClockS() const { return -1.0; }
};

}  // namespace riftlab::app
