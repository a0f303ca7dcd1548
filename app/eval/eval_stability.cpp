#include "app/eval/eval_stability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/config.hpp"
#include "app/plot/png_plot.hpp"
#include "app/progress.hpp"
#include "app/sources/replay_source.hpp"
#include "tracker/eval/stability_eval.hpp"
#include "tracker/log/imu_log.hpp"
#include "tracker/sim/imu_model.hpp"
#include "tracker/units.hpp"

namespace riftlab::app {

namespace {

namespace eval = tracker::eval;

struct Input {
    std::string name;
    std::vector<tracker::ImuSample> samples;
};

// "sim:SCENARIO[:SEED]": the simulated head with DK1 sensor errors, generated in memory.
Expected<Input> simulate(const std::string& spec, const EvalStabilityOptions& o) {
    std::string rest = spec.substr(4);
    std::uint64_t seed = 1;
    if (const auto colon = rest.find(':'); colon != std::string::npos) {
        const std::string s = rest.substr(colon + 1);
        rest = rest.substr(0, colon);
        char* end = nullptr;
        const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
        if (s.empty() || *end != '\0' || s[0] == '-') {
            return makeError(ErrorCode::kInvalidArgument, spec + ": the seed must be a whole number");
        }
        seed = v;
    }
    std::optional<double> heading;
    if (o.start_heading_deg) heading = -*o.start_heading_deg * kDegToRad;
    auto motion = tracker::sim::makeScenario(rest, o.seconds, seed, heading);
    if (!motion) return makeError(ErrorCode::kInvalidArgument, spec + ": " + motion.error().message);
    tracker::sim::SimulatedImu imu(std::move(*motion), tracker::sim::ImuModelParams{}, seed);
    Input in;
    in.name = spec;
    const long n = static_cast<long>(std::llround(o.seconds / imu.periodS()));
    in.samples.reserve(static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i) in.samples.push_back(imu.next());
    return in;
}

Expected<Input> readInput(const std::string& spec, const EvalStabilityOptions& o) {
    if (spec.rfind("sim:", 0) == 0) return simulate(spec, o);
    auto log = readCheckedLogColumns(spec);
    if (!log) return makeError(log.error().code, log.error().message);
    return Input{log->name, log->samples()};
}

nlohmann::json toJson(const eval::StabilityResult& r) {
    return {{"name", r.name},
            {"max_correction_deg_s", r.max_correction_deg_s},
            {"p99_correction_deg_s", r.p99_correction_deg_s},
            {"windows_over_bound", r.windows_over_bound},
            {"max_correction_at_s", r.max_correction_at_s},
            {"windows", r.windows},
            {"samples", r.samples},
            {"total_correction_deg", r.total_correction_deg},
            {"pending_error_end_deg", r.pending_error_end_deg}};
}

std::string safeFileName(const std::string& name) {
    std::string s;
    for (char c : name) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
    return s;
}

// Correction speed over time with the bound: bins of the plot width keep each bin's largest correction (a short
// excursion stays visible) and smallest bound.
Expected<void> plotResult(const eval::StabilityResult& r, const std::string& path) {
    plot::Series corr{"display correction", {}, {}, plot::seriesColour(0)};
    plot::Series bound{"bound", {}, {}, plot::seriesColour(3)};
    const std::size_t n = r.t_s.size();
    const std::size_t bins = std::min<std::size_t>(n, 1500);
    for (std::size_t b = 0; b < bins; ++b) {
        const std::size_t lo = b * n / bins, hi = std::max(lo + 1, (b + 1) * n / bins);
        float c = 0.0f, bd = r.bound_deg_s[lo];
        for (std::size_t i = lo; i < hi; ++i) {
            c = std::max(c, r.correction_deg_s[i]);
            bd = std::min(bd, r.bound_deg_s[i]);
        }
        corr.x.push_back(r.t_s[lo]);
        corr.y.push_back(c);
        bound.x.push_back(r.t_s[lo]);
        bound.y.push_back(bd);
    }
    plot::PlotOptions po;
    char y_label[128];
    std::snprintf(y_label, sizeof y_label, "correction over 100 ms [deg/s]: max %.2f, p99 %.2f", r.max_correction_deg_s,
                  r.p99_correction_deg_s);
    po.title = r.name;
    po.x_label = "time since the first sample [s]";
    po.y_label = y_label;
    po.y_min = 0.0;
    po.y_max = std::max({1.0, 1.1 * r.max_bound_deg_s, 1.1 * r.max_correction_deg_s});
    return plot::writeLinePlot(path, {corr, bound}, po);  // a temp file renamed once complete (atomic_file)
}

}  // namespace

int runEvalStability(const EvalStabilityOptions& o) {
    const char* who = "riftlab eval stability: ";
    if (!(o.window_ms > 0.0) || !std::isfinite(o.window_ms) || !std::isfinite(o.skip_start_s) || !(o.seconds > 0.0) ||
        !std::isfinite(o.seconds)) {
        std::cerr << who << "--window-ms and --seconds must be finite and > 0, --skip-start-s finite\n";
        return kExitUsage;
    }
    AppConfig config;
    if (!o.config_path.empty()) {
        auto loaded = loadConfig(o.config_path, false);
        if (!loaded) {
            std::cerr << who << loaded.error().message << "\n";
            return kExitUsage;
        }
        config = *loaded;
    }
    for (const std::string& s : o.sets) {
        if (auto ok = setFromText(config, s); !ok) {
            std::cerr << who << ok.error().message << "\n";
            return kExitUsage;
        }
    }
    const tracker::TrackerParams params = trackerParams(config);
    eval::StabilityParams sp;
    sp.window_s = o.window_ms * 1e-3;
    sp.skip_start_s = o.skip_start_s;
    if (!o.out.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o.out, ec);
        if (ec) {
            std::cerr << who << "cannot create " << o.out << ": " << ec.message() << "\n";
            return kExitFailure;
        }
    }

    std::vector<eval::StabilityResult> results;
    Progress progress("eval stability", static_cast<std::int64_t>(o.inputs.size()),
                      {.quiet = o.quiet || o.inputs.size() < 2, .unit = "inputs"});
    for (const std::string& spec : o.inputs) {
        auto in = readInput(spec, o);
        if (!in) {
            std::cerr << who << in.error().message << "\n";
            return in.error().code == ErrorCode::kInvalidArgument && spec.rfind("sim:", 0) == 0 ? kExitUsage
                                                                                                : kExitFailure;
        }
        eval::StabilityResult r = eval::evaluateStability(in->name, in->samples, params, sp);
        if (r.windows == 0) {
            std::cerr << who << spec << ": no window to score (" << r.samples << " samples accepted; the first "
                      << o.skip_start_s << " s are not scored)\n";
            return kExitFailure;
        }
        if (!o.out.empty()) {
            const std::string path =
                (std::filesystem::path(o.out) / ("stability_" + safeFileName(r.name) + ".png")).string();
            if (auto ok = plotResult(r, path); !ok) {
                std::cerr << who << ok.error().message << "\n";
                return kExitFailure;
            }
        }
        // The series are only needed for the plot and the pooled p99: keep the speeds, drop the rest.
        r.t_s.clear();
        r.t_s.shrink_to_fit();
        r.bound_deg_s.clear();
        r.bound_deg_s.shrink_to_fit();
        results.push_back(std::move(r));
        progress.add();
    }
    progress.finish();
    const eval::StabilityResult pooled = eval::poolStability(results);

    if (o.json) {
        nlohmann::json j;
        j["files"] = nlohmann::json::array();
        for (const auto& r : results) j["files"].push_back(toJson(r));
        nlohmann::json p = toJson(pooled);
        p.erase("name");
        j["pooled"] = p;
        j["window_ms"] = o.window_ms;
        j["skip_start_s"] = o.skip_start_s;
        std::cout << j.dump(2) << "\n";
    } else {
        std::printf("display correction beyond the gyro integration, deg/s over %.0f ms windows after %.2f s\n",
                    o.window_ms, o.skip_start_s);
        std::printf("%-34s %10s %10s %9s %11s %10s %10s\n", "input", "max", "p99", "at [s]", "over_bound", "windows",
                    "left [deg]");
        const auto row = [](const eval::StabilityResult& r) {
            std::printf("%-34s %10.4f %10.4f %9.2f %11ld %10ld %10.3f\n", r.name.c_str(), r.max_correction_deg_s,
                        r.p99_correction_deg_s, r.max_correction_at_s, r.windows_over_bound, r.windows,
                        r.pending_error_end_deg);
        };
        for (const auto& r : results) row(r);
        row(pooled);
    }
    if (!o.out.empty() && !o.quiet) std::cerr << who << "wrote " << results.size() << " plots to " << o.out << "\n";
    return kExitOk;
}

}  // namespace riftlab::app
