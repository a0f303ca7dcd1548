#include "app/run_sim.hpp"

#include <cstdint>
#include <iostream>
#include <optional>
#include <string>

#include "app/atomic_file.hpp"
#include "app/commands.hpp"
#include "app/progress.hpp"
#include "tracker/frames.hpp"
#include "tracker/log/imu_log.hpp"
#include "tracker/sim/imu_model.hpp"
#include "tracker/units.hpp"

namespace riftlab::app {

int runSim(const SimOptions& o) {
    namespace sim = tracker::sim;
    if (o.list) {
        for (const std::string& n : sim::scenarioNames()) std::cout << n << "  " << sim::scenarioDescription(n) << "\n";
        return kExitOk;
    }
    if (o.out.empty()) {
        std::cerr << "riftlab sim: --out FILE.csv is required (or --list)\n";
        return kExitUsage;
    }
    std::optional<double> heading_rad;
    if (o.start_heading_deg) heading_rad = -*o.start_heading_deg * kDegToRad;  // east of north = about -Y
    Expected<sim::HeadMotion> motion = sim::makeScenario(o.scenario, o.seconds, o.seed, heading_rad);
    if (!motion) {
        std::cerr << "riftlab sim: " << motion.error().message << "\n";
        return kExitUsage;
    }
    sim::ImuModelParams params;
    params.errors_enabled = !o.ideal;
    params.mag.magnet_enabled = o.magnet;
    sim::SimulatedImu imu(std::move(*motion), params, o.seed);
    tracker::log::ImuLogWriter writer;
    // Into OUT.partial, renamed over OUT when complete (app/atomic_file.hpp).
    Expected<StreamOutput> stream = StreamOutput::open(o.out);
    if (auto r = stream ? writer.open(stream->fd(), stream->path(), "gauss", tracker::log::GroundTruthFrame::kWorld)
                        : Expected<void>(stream.error());
        !r) {
        std::cerr << "riftlab sim: " << r.error().message << "\n";
        return kExitFailure;
    }
    const long n = static_cast<long>(std::llround(o.seconds / imu.periodS()));
    Progress progress("sim", n, {.unit = "samples"});
    for (long i = 0; i < n; ++i) {
        if (i % 1000 == 0) progress.set(i);
        tracker::log::LogRecord rec;
        rec.sample = imu.next();
        rec.gt_orientation = imu.truth().world_from_head * tracker::kHeadFromImu;  // world_from_imu
        rec.gt_position_m = imu.truth().position_world;
        if (auto r = writer.append(rec); !r) {
            std::cerr << "riftlab sim: " << r.error().message << "\n";
            return kExitFailure;
        }
    }
    progress.set(n);
    progress.finish();
    Expected<void> closed = writer.close();
    if (closed) closed = stream->commit();
    if (auto r = closed; !r) {
        std::cerr << "riftlab sim: " << r.error().message << "\n";
        return kExitFailure;
    }
    std::cerr << "riftlab sim: wrote " << n << " samples (" << o.seconds << " s, scenario " << o.scenario << ", seed "
              << o.seed << ", start heading " << -imu.motion().start_heading_rad * kRadToDeg << " deg) to " << o.out
              << "\n";
    return kExitOk;
}

}  // namespace riftlab::app
