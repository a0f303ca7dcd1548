#include "app/sources/sim_source.hpp"

#include <cmath>

namespace riftlab::app {

Expected<SimSource> SimSource::create(const std::string& scenario, double seconds, std::uint64_t seed,
                                      const tracker::sim::ImuModelParams& params) {
    auto motion = tracker::sim::makeScenario(scenario, seconds, seed);
    if (!motion) return motion.error();
    return SimSource(tracker::sim::SimulatedImu(std::move(*motion), params, seed), scenario, seconds);
}

SimSource::SimSource(tracker::sim::SimulatedImu imu, std::string scenario, double seconds)
    : imu_(std::move(imu)),
      scenario_(std::move(scenario)),
      seconds_(seconds),
      total_(static_cast<long>(std::llround(seconds / imu_.periodS()))) {}

void SimSource::read(double now_s, std::vector<tracker::ImuSample>& out) {
    // The next sample's time is (produced_ + 1) * period, exactly as the generator computes it.
    while (produced_ < total_ && (produced_ + 1) * imu_.periodS() <= now_s + 1e-12) {
        out.push_back(imu_.next());
        ++produced_;
        ++stats_.samples;
        ++stats_.packets;
    }
}

std::string SimSource::description() const {
    return "simulated head '" + scenario_ + "' (" + std::to_string(static_cast<int>(seconds_)) +
           " s, 1 kHz, DK1 sensor model)";
}

}  // namespace riftlab::app
