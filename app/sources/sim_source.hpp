// A SampleSource over the simulated head and DK1 sensors (tracker/sim): samples with t_s <= now_s, so a headless
// run steps time exactly. Units as ImuSample (mag in gauss). Ground truth of the newest sample is kept.
#pragma once

#include <cstdint>
#include <string>

#include "app/sources/sample_source.hpp"
#include "base/expected.hpp"
#include "tracker/sim/imu_model.hpp"

namespace riftlab::app {

class SimSource : public SampleSource {
public:
    // Error (kInvalidArgument) for an unknown scenario or a length <= 0 s.
    static Expected<SimSource> create(const std::string& scenario, double seconds, std::uint64_t seed,
                                      const tracker::sim::ImuModelParams& params = {});

    void read(double now_s, std::vector<tracker::ImuSample>& out) override;
    bool live() const override { return false; }
    bool finished() const override { return produced_ >= total_; }
    std::string description() const override;
    SourceStats stats() const override { return stats_; }
    const tracker::sim::HeadTruth& truth() const { return imu_.truth(); }

private:
    SimSource(tracker::sim::SimulatedImu imu, std::string scenario, double seconds);

    tracker::sim::SimulatedImu imu_;
    std::string scenario_;
    double seconds_ = 0.0;
    long total_ = 0;
    long produced_ = 0;
    SourceStats stats_;
};

}  // namespace riftlab::app
