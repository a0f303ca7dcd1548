#include "app/commands/sim.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "app/common/atomic_file.hpp"
#include "app/common/exit_codes.hpp"
#include "app/common/progress.hpp"
#include "tracker/frames.hpp"
#include "tracker/log/log_writer.hpp"
#include "tracker/sim/imu_model.hpp"
#include "tracker/sim/trajectory.hpp"
#include "tracker/units.hpp"

namespace riftlab::app {

Expected<SimGap> parseSimGap(std::string_view text) {
    const std::string t(text);
    auto bad = [&t](const std::string& why) {
        return makeError(ErrorCode::kInvalidArgument,
                         "'" + t + "': " + why + " (T:D, start and length in s, e.g. 20:2)");
    };
    const std::size_t colon = t.find(':');
    if (colon == std::string::npos) return bad("no ':'");
    SimGap g;
    if (!CLI::detail::lexical_cast(t.substr(0, colon), g.start_s) || !std::isfinite(g.start_s)) {
        return bad("the start is not a finite number");
    }
    if (!CLI::detail::lexical_cast(t.substr(colon + 1), g.length_s) || !std::isfinite(g.length_s)) {
        return bad("the length is not a finite number");
    }
    if (g.start_s < 0.0) return bad("the start must be >= 0 s");
    if (!(g.length_s > 0.0)) return bad("the length must be > 0 s");
    return g;
}

Expected<std::vector<SimGap>> parseSimGaps(const std::vector<std::string>& texts, double seconds) {
    std::vector<SimGap> gaps;
    for (const std::string& text : texts) {
        auto g = parseSimGap(text);
        if (!g) return makeError(g.error().code, "--gap " + g.error().message);
        if (!(g->start_s + g->length_s < seconds)) {
            std::ostringstream why;
            why << "--gap '" << text << "': the gap must end before the run does (--seconds " << seconds
                << "), so that samples come back after it";
            return makeError(ErrorCode::kInvalidArgument, why.str());
        }
        gaps.push_back(*g);
    }
    std::sort(gaps.begin(), gaps.end(), [](const SimGap& a, const SimGap& b) { return a.start_s < b.start_s; });
    for (std::size_t i = 1; i < gaps.size(); ++i) {
        const SimGap& a = gaps[i - 1];
        if (gaps[i].start_s < a.start_s + a.length_s) {
            std::ostringstream why;
            why << "--gap " << a.start_s << ":" << a.length_s << " and --gap " << gaps[i].start_s << ":"
                << gaps[i].length_s << " overlap";
            return makeError(ErrorCode::kInvalidArgument, why.str());
        }
    }
    return gaps;
}

Expected<tracker::sim::HeadMotion> trajectoryMotion(const std::string& path, double start_heading_rad) {
    namespace sim = tracker::sim;
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(ErrorCode::kNotFound, "cannot open the trajectory " + path);
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) return makeError(ErrorCode::kIo, "cannot read the trajectory " + path);
    Expected<std::vector<sim::TrajectorySample>> samples = sim::parseTrajectoryCsv(text.str(), path);
    if (!samples) return samples.error();
    Expected<sim::OrientationSpline> spline = sim::OrientationSpline::fit(*samples);
    if (!spline) return makeError(spline.error().code, path + ": " + spline.error().message);
    sim::HeadMotion m;
    m.start_heading_rad = start_heading_rad;
    m.head_trajectory = std::make_shared<const sim::OrientationSpline>(std::move(*spline));
    return m;
}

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
    double seconds = o.seconds;
    std::string what = "scenario " + o.scenario;
    std::optional<double> heading_rad;
    if (o.start_heading_deg) heading_rad = -*o.start_heading_deg * kDegToRad;  // east of north = about -Y
    Expected<sim::HeadMotion> motion = sim::HeadMotion{};
    if (!o.trajectory.empty()) {
        Expected<sim::HeadMotion> traced = trajectoryMotion(o.trajectory, heading_rad.value_or(0.0));
        if (!traced) {
            std::cerr << "riftlab sim: " << traced.error().message << "\n";
            return traced.error().code == ErrorCode::kNotFound ? kExitFailure : kExitUsage;
        }
        const double trace_s = traced->head_trajectory->durationS();
        if (o.seconds_given && seconds > trace_s + 1e-9) {
            std::cerr << "riftlab sim: --seconds " << seconds << " is longer than the trajectory (" << trace_s
                      << " s in " << o.trajectory << ")\n";
            return kExitUsage;
        }
        if (!o.seconds_given) seconds = std::floor(trace_s * 1000.0) / 1000.0;  // whole 1 kHz samples
        std::ostringstream w;
        w << "trajectory " << o.trajectory << ", grid step " << traced->head_trajectory->stepS() * 1e3 << " ms";
        what = w.str();
        motion = std::move(traced);
    } else {
        motion = sim::makeScenario(o.scenario, seconds, o.seed, heading_rad);
        if (!motion) {
            std::cerr << "riftlab sim: " << motion.error().message << "\n";
            return kExitUsage;
        }
    }
    const Expected<std::vector<SimGap>> gaps = parseSimGaps(o.gaps, seconds);
    if (!gaps) {
        std::cerr << "riftlab sim: " << gaps.error().message << "\n";
        return kExitUsage;
    }
    sim::ImuModelParams params;
    params.errors_enabled = !o.ideal;
    params.mag.magnet_enabled = o.magnet;
    sim::SimulatedImu imu(std::move(*motion), params, o.seed);
    tracker::log::ImuLogWriter writer;
    // Into OUT.partial, renamed over OUT when complete (app/common/atomic_file.hpp).
    Expected<StreamOutput> stream = StreamOutput::open(o.out);
    if (auto r = stream ? writer.open(stream->fd(), stream->path(), "gauss", tracker::log::GroundTruthFrame::kWorld)
                        : Expected<void>(stream.error());
        !r) {
        std::cerr << "riftlab sim: " << r.error().message << "\n";
        return kExitFailure;
    }
    const long n = static_cast<long>(std::llround(seconds / imu.periodS()));
    Progress progress("sim", n, {.unit = "samples"});
    long left_out = 0;
    for (long i = 0; i < n; ++i) {
        if (i % 1000 == 0) progress.set(i);
        tracker::log::LogRecord rec;
        rec.sample = imu.next();  // in a gap too: the sensors and the head go on
        const double t = rec.sample.t_s;
        if (std::any_of(gaps->begin(), gaps->end(), [t](const SimGap& g) { return g.covers(t); })) {
            ++left_out;
            continue;
        }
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
    std::cerr << "riftlab sim: wrote " << n - left_out << " samples (" << seconds << " s, " << what << ", seed "
              << o.seed << ", start heading " << -imu.motion().start_heading_rad * kRadToDeg + 0.0 << " deg";
    if (left_out > 0) std::cerr << "; " << left_out << " left out in " << gaps->size() << " gap(s)";
    std::cerr << ") to " << o.out << "\n";
    return kExitOk;
}

}  // namespace riftlab::app
