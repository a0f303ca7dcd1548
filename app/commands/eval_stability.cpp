#include "app/commands/eval_stability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/common/atomic_file.hpp"
#include "app/common/exit_codes.hpp"
#include "app/common/progress.hpp"
#include "app/config/config.hpp"
#include "app/eval/provenance.hpp"
#include "app/plot/png_plot.hpp"
#include "app/sources/replay_source.hpp"
#include "tracker/eval/stability_eval.hpp"
#include "tracker/frames.hpp"
#include "tracker/log/imu_log.hpp"
#include "tracker/math.hpp"
#include "tracker/sim/imu_model.hpp"
#include "tracker/units.hpp"

namespace riftlab::app {

namespace {

namespace eval = tracker::eval;

// The parameters eval stability uses: the filter's (with the stored magnetometer fit) and the display's.
const std::vector<std::string> kUsedPrefixes = {"fusion.", "display.", "mag_calibration."};

struct Input {
    std::string name;
    std::vector<tracker::ImuSample> samples;
    std::vector<Eigen::Quaterniond> truth;  // world_from_head per sample (NaN: none), or empty
    bool optical_truth = false;             // ENU ground truth (BROAD's optical reference): 1 s world windows
};

// Times from the first sample, as `riftlab demo --replay` feeds them (ReplaySource rebases to the first sample).
void rebase(std::vector<tracker::ImuSample>& samples) {
    if (samples.empty()) return;
    const double t_first = samples.front().t_s;
    for (tracker::ImuSample& s : samples) s.t_s = s.t_s - t_first + 0.0;
}

// "sim:SCENARIO[:SEED]": the simulated head with DK1 sensor errors (or ideal ones), generated in memory, with its
// truth.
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
    tracker::sim::ImuModelParams imu_params;
    imu_params.errors_enabled = !o.ideal;
    tracker::sim::SimulatedImu imu(std::move(*motion), imu_params, seed);
    Input in;
    in.name = spec;
    const long n = static_cast<long>(std::llround(o.seconds / imu.periodS()));
    in.samples.reserve(static_cast<std::size_t>(n));
    in.truth.reserve(static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i) {
        in.samples.push_back(imu.next());
        in.truth.push_back(imu.truth().world_from_head);
    }
    rebase(in.samples);
    return in;
}

// A log: its ground truth (gt_q: world_from_imu in the world (sim logs) or in ENU (BROAD)) as world_from_head.
Expected<Input> readInput(const std::string& spec, const EvalStabilityOptions& o) {
    if (spec.rfind("sim:", 0) == 0) return simulate(spec, o);
    auto log = readCheckedLogColumns(spec);
    if (!log) return makeError(log.error().code, log.error().message);
    Input in{log->name, log->samples(), {}, false};
    rebase(in.samples);
    using tracker::log::GroundTruthFrame;
    if (log->gt_frame != GroundTruthFrame::kNone && log->gt_q.size() == in.samples.size()) {
        const Eigen::Quaterniond world_from_gt = log->gt_frame == GroundTruthFrame::kEnu
                                                     ? tracker::enuFromWorld().conjugate()
                                                     : Eigen::Quaterniond::Identity();
        in.optical_truth = log->gt_frame == GroundTruthFrame::kEnu;
        in.truth.reserve(log->gt_q.size());
        for (const Eigen::Quaterniond& gt_from_imu : log->gt_q) {
            in.truth.push_back(tracker::isFinite(gt_from_imu)
                                   ? Eigen::Quaterniond(world_from_gt * gt_from_imu * tracker::kHeadFromImu.conjugate())
                                   : gt_from_imu);
        }
    }
    return in;
}

nlohmann::json numberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json toJson(const eval::StabilityResult& r, bool pooled) {
    const eval::LimiterCheck& l = r.limiter;
    nlohmann::json j = {{"name", r.name},
                        {"samples", r.samples},
                        {"limiter_max_correction_deg_s", l.max_correction_deg_s},
                        {"limiter_p99_correction_deg_s", l.p99_correction_deg_s},
                        {"limiter_windows_over_bound", l.windows_over_bound},
                        {"limiter_max_correction_at_s", l.max_correction_at_s},
                        {"limiter_windows", l.windows},
                        {"limiter_total_correction_deg", l.total_correction_deg},
                        {"limiter_pending_error_end_deg", l.pending_error_end_deg}};
    // The truth's keys (null without truth). Pooled: no alignment (one per input), the worst input's mean.
    using T = eval::TruthCheck;
    static const std::pair<const char*, double T::*> kNumbers[] = {
        {"align_at_s", &T::align_at_s},
        {"align_heading_deg", &T::align_heading_deg},
        {"display_mean_err_deg", &T::mean_err_deg},
        {"display_p99_err_deg", &T::p99_err_deg},
        {"display_max_err_deg", &T::max_err_deg},
        {"display_mean_err_after_30s_deg", &T::mean_err_after_deg},
        {"max_file_mean_err_after_30s_deg", &T::max_file_mean_err_after_deg},
        {"world_motion_max_deg_s", &T::world_motion_max_deg_s},
        {"world_motion_max_at_s", &T::world_motion_max_at_s},
        {"world_motion_bound_at_max_deg_s", &T::world_motion_bound_at_max_deg_s},
        {"world_motion_p99_deg_s", &T::world_motion_p99_deg_s}};
    static const std::pair<const char*, long T::*> kCounts[] = {
        {"truth_samples", &T::samples},
        {"world_motion_windows", &T::windows},
        {"world_motion_windows_over_bound", &T::windows_over_bound},
        {"world_motion_windows_over_bound_margin", &T::windows_over_margin},
        {"world_motion_windows_skipped", &T::windows_skipped}};
    const std::optional<T>& t = r.truth;
    for (const auto& [key, field] : kNumbers) {
        const std::string k = key;
        if (pooled ? k.rfind("align_", 0) == 0 : k.rfind("max_file_", 0) == 0) continue;
        j[k] = t ? numberOrNull((*t).*field) : nullptr;
    }
    for (const auto& [key, field] : kCounts) j[key] = t ? nlohmann::json((*t).*field) : nullptr;
    j["truth_samples"] = t ? t->samples : 0;
    j["time_to_within_1deg_s"] = t && t->time_to_within_s ? nlohmann::json(*t->time_to_within_s) : nullptr;
    j["world_window_ms"] = t && t->world_window_s > 0.0 ? nlohmann::json(t->world_window_s * 1e3) : nullptr;
    return j;
}

std::string safeFileName(const std::string& name) {
    std::string s;
    for (char c : name) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
    return s;
}

// Bins of the plot width: each bin keeps its largest value of `top` (a short excursion stays visible) and smallest
// of `low` (may be null).
void binSeries(const std::vector<double>& t, const std::vector<float>& top, const std::vector<float>* low,
               plot::Series& top_out, plot::Series* low_out) {
    const std::size_t n = t.size();
    const std::size_t bins = std::min<std::size_t>(n, 1500);
    for (std::size_t b = 0; b < bins; ++b) {
        const std::size_t lo = b * n / bins, hi = std::max(lo + 1, (b + 1) * n / bins);
        float c = top[lo], bd = low ? (*low)[lo] : 0.0f;
        for (std::size_t i = lo; i < hi; ++i) {
            c = std::max(c, top[i]);
            if (low) bd = std::min(bd, (*low)[i]);
        }
        top_out.x.push_back(t[lo]);
        top_out.y.push_back(c);
        if (low_out) {
            low_out->x.push_back(t[lo]);
            low_out->y.push_back(bd);
        }
    }
}

// With truth: the display error over time, and the apparent world motion with the bound of the true speed. Without:
// the limiter's correction speed with the bound of the filter's speed.
Expected<void> plotResult(const eval::StabilityResult& r, const std::string& path) {
    char label[160];
    plot::PlotOptions po;
    po.x_label = "time since the first sample [s]";
    po.y_min = 0.0;
    if (!r.truth) {
        plot::Series corr{"display correction", {}, {}, plot::seriesColour(0)};
        plot::Series bound{"bound (filter's speed)", {}, {}, plot::seriesColour(3)};
        binSeries(r.limiter.t_s, r.limiter.correction_deg_s, &r.limiter.bound_deg_s, corr, &bound);
        std::snprintf(label, sizeof label, "limiter: correction over the window [deg/s]: max %.2f, p99 %.2f",
                      r.limiter.max_correction_deg_s, r.limiter.p99_correction_deg_s);
        po.title = r.name + " (no ground truth)";
        po.y_label = label;
        po.y_max = std::max({1.0, 1.1 * r.limiter.max_bound_deg_s, 1.1 * r.limiter.max_correction_deg_s});
        return plot::writeLinePlot(path, {corr, bound}, po);  // a temp file renamed once complete (atomic_file)
    }
    const eval::TruthCheck& t = *r.truth;
    plot::Panel err{{plot::Series{"display error (max per column)", {}, {}, plot::seriesColour(0)}}, po};
    binSeries(t.t_s, t.err_deg, nullptr, err.series[0], nullptr);
    err.options.title = r.name + ": the display against the truth";
    std::snprintf(label, sizeof label, "display error [deg], heading aligned at %.2f s: mean %.2f, after 30 s %.2f",
                  t.align_at_s, t.mean_err_deg, t.mean_err_after_deg);
    err.options.y_label = label;
    err.options.y_max = std::max(1.0, 1.1 * t.max_err_deg);
    plot::Panel motion{{plot::Series{"world motion", {}, {}, plot::seriesColour(0)},
                        plot::Series{"bound (true speed)", {}, {}, plot::seriesColour(3)}},
                       po};
    binSeries(t.window_t_s, t.motion_deg_s, &t.bound_deg_s, motion.series[0], &motion.series[1]);
    motion.options.title = "apparent world motion";
    std::snprintf(label, sizeof label, "over %.0f ms [deg/s]: max %.2f, p99 %.2f, %ld of %ld windows over the bound",
                  t.world_window_s * 1e3, t.world_motion_max_deg_s, t.world_motion_p99_deg_s, t.windows_over_bound,
                  t.windows);
    motion.options.y_label = label;
    motion.options.y_max = std::max({1.0, 1.1 * t.max_bound_deg_s, 1.1 * t.world_motion_max_deg_s});
    if (motion.series[0].x.empty()) motion.series.clear();  // too short for a window: the error alone
    std::vector<plot::Panel> panels{err};
    if (!motion.series.empty()) panels.push_back(motion);
    return plot::writeStackedLinePlots(path, panels);  // a temp file renamed once complete (atomic_file)
}

// Per accepted sample: the time since the first sample, the display (world_from_head as shown, before the heading
// alignment; w >= 0, as frames.csv writes it) and the aligned error where there is truth.
Expected<void> writePoseCsv(const eval::StabilityResult& r, const std::string& path) {
    std::string out = "t_s,q_w,q_x,q_y,q_z,display_err_deg\n";
    char line[160];
    std::size_t k = 0;
    const std::vector<double>* tt = r.truth ? &r.truth->t_s : nullptr;
    for (std::size_t i = 0; i < r.pose_t_s.size(); ++i) {
        const Eigen::Quaterniond q = tracker::canonical(r.display_world_from_head[i]);
        char err[32] = "";
        if (tt && k < tt->size() && (*tt)[k] == r.pose_t_s[i]) {
            std::snprintf(err, sizeof err, "%.6f", r.truth->err_deg[k]);
            ++k;
        }
        std::snprintf(line, sizeof line, "%.6f,%.9f,%.9f,%.9f,%.9f,%s\n", r.pose_t_s[i], q.w(), q.x(), q.y(), q.z(),
                      err);
        out += line;
    }
    return writeFileAtomic(path, out);
}

void printTables(const std::vector<eval::StabilityResult>& results, const eval::StabilityResult& pooled,
                 const EvalStabilityOptions& o) {
    std::printf(
        "the display against the truth (heading aligned once at 0.5 s): error [deg], mean, p99, mean after "
        "30 s, time to within 1 deg [s]; apparent world motion [deg/s] over the window: max, the bound of the "
        "true speed there, windows over the bound (and over it + 0.5 deg/s)\n");
    int w = 34;  // the names' column: as wide as the longest name
    for (const auto& r : results) w = std::max(w, static_cast<int>(r.name.size()));
    std::printf("%-*s %9s %9s %9s %9s %9s %8s %9s %11s %10s %9s\n", w, "input", "mean", "p99", "after_30s", "within_1",
                "window_ms", "max", "bound_max", "over_bound", "over_+0.5", "windows");
    const auto truth_row = [w](const eval::StabilityResult& r) {
        if (!r.truth) {
            std::printf("%-*s (no ground truth)\n", w, r.name.c_str());
            return;
        }
        const eval::TruthCheck& t = *r.truth;
        char within[32] = "never";
        if (t.time_to_within_s) std::snprintf(within, sizeof within, "%.2f", *t.time_to_within_s);
        char window[32] = "mixed";
        if (t.world_window_s > 0.0) std::snprintf(window, sizeof window, "%.0f", t.world_window_s * 1e3);
        std::printf("%-*s %9.3f %9.3f %9.3f %9s %9s %8.3f %9.3f %11ld %10ld %9ld\n", w, r.name.c_str(), t.mean_err_deg,
                    t.p99_err_deg, t.mean_err_after_deg, within, window, t.world_motion_max_deg_s,
                    t.world_motion_bound_at_max_deg_s, t.windows_over_bound, t.windows_over_margin, t.windows);
    };
    for (const auto& r : results) truth_row(r);
    truth_row(pooled);
    if (pooled.truth) {
        std::printf("pooled over the samples; worst input's mean after 30 s: %.3f deg\n",
                    pooled.truth->max_file_mean_err_after_deg);
    }
    std::printf(
        "\nlimiter self-check: display correction beyond the gyro integration, deg/s over %.0f ms windows "
        "after %.2f s, against the bound of the filter's own speed\n",
        o.window_ms, o.skip_start_s);
    std::printf("%-*s %10s %10s %9s %11s %10s %10s\n", w, "input", "max", "p99", "at [s]", "over_bound", "windows",
                "left [deg]");
    const auto row = [w](const eval::StabilityResult& r) {
        const eval::LimiterCheck& l = r.limiter;
        std::printf("%-*s %10.4f %10.4f %9.2f %11ld %10ld %10.3f\n", w, r.name.c_str(), l.max_correction_deg_s,
                    l.p99_correction_deg_s, l.max_correction_at_s, l.windows_over_bound, l.windows,
                    l.pending_error_end_deg);
    };
    for (const auto& r : results) row(r);
    row(pooled);
}

// Provenance of the inputs: a file's name, size and SHA-256; a simulated head (sim:SCENARIO[:SEED], made in memory
// from the seed and the options) its name, with null size and digest.
Expected<nlohmann::json> inputsProvenance(const std::vector<std::string>& specs) {
    nlohmann::json all = nlohmann::json::array();
    for (const std::string& spec : specs) {
        if (spec.rfind("sim:", 0) == 0) {
            all.push_back({{"name", spec}, {"size_bytes", nullptr}, {"sha256", nullptr}, {"simulated", true}});
            continue;
        }
        auto one = inputsJson({spec});
        if (!one) return one.error();
        all.push_back(one->at(0));
    }
    return all;
}

// What --json prints and results.json holds: each input's figures, the pooled ones, the judge, the provenance.
nlohmann::json reportJson(const std::vector<eval::StabilityResult>& results, const eval::StabilityResult& pooled,
                          const EvalStabilityOptions& o, const nlohmann::json& provenance) {
    nlohmann::json j;
    j["files"] = nlohmann::json::array();
    for (const auto& r : results) j["files"].push_back(toJson(r, false));
    nlohmann::json p = toJson(pooled, true);
    p.erase("name");
    j["pooled"] = p;
    j["limiter_window_ms"] = o.window_ms;
    j["skip_start_s"] = o.skip_start_s;
    j["align_at_s"] = 0.5;
    j["margin_deg_s"] = 0.5;
    const tracker::DisplayParams judge;  // the bound world motion is judged by: the limiter's defaults
    j["judge_bound"] = {{"correction_still_deg_s", judge.correction_still_deg_s},
                        {"correction_speed_fraction", judge.correction_speed_fraction},
                        {"correction_max_deg_s", judge.correction_max_deg_s}};
    j["provenance"] = provenance;
    return j;
}

// results.csv: the provenance on the first line (one JSON object after "# provenance "), then one row per input and
// the pooled row, a column per key of the JSON's figures (empty where the JSON has null or no such key).
std::string resultsCsv(const nlohmann::json& report) {
    std::vector<std::string> keys;
    for (const auto& f : report.at("files")) {
        for (auto it = f.begin(); it != f.end(); ++it) {
            if (it.key() != "name" && std::find(keys.begin(), keys.end(), it.key()) == keys.end())
                keys.push_back(it.key());
        }
    }
    std::sort(keys.begin(), keys.end());
    std::string csv = "# provenance " + report.at("provenance").dump() + "\ninput";
    for (const std::string& k : keys) csv += "," + k;
    csv += "\n";
    const auto row = [&](const std::string& name, const nlohmann::json& f) {
        std::string quoted = name;
        if (quoted.find_first_of(",\"\n") != std::string::npos) {
            std::string q = "\"";
            for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
            quoted = q + "\"";
        }
        csv += quoted;
        for (const std::string& k : keys) {
            csv += ",";
            if (f.contains(k) && !f.at(k).is_null()) csv += f.at(k).dump();
        }
        csv += "\n";
    };
    for (const auto& f : report.at("files")) row(f.at("name").get<std::string>(), f);
    row("pooled", report.at("pooled"));
    return csv;
}

}  // namespace

int runEvalStability(const EvalStabilityOptions& o) {
    const char* who = "riftlab eval stability: ";
    if (!(o.window_ms > 0.0) || !std::isfinite(o.window_ms) || !std::isfinite(o.skip_start_s) || !(o.seconds > 0.0) ||
        !std::isfinite(o.seconds) ||
        (o.world_window_ms && (!(*o.world_window_ms > 0.0) || !std::isfinite(*o.world_window_ms)))) {
        std::cerr << who
                  << "--window-ms, --world-window-ms and --seconds must be finite and > 0, --skip-start-s finite\n";
        return kExitUsage;
    }
    if (o.csv && o.out.empty()) {
        std::cerr << who << "--csv writes into the --out folder: give --out DIR too\n";
        return kExitUsage;
    }
    auto loaded = evalConfig(o.config_path, o.sets, kUsedPrefixes, "eval stability");
    if (!loaded) {
        std::cerr << who << loaded.error().message << "\n";
        return kExitUsage;
    }
    const AppConfig& config = *loaded;
    const tracker::TrackerParams params = trackerParams(config);
    if (!o.out.empty()) {
        // Before anything is written: an earlier run's folder is not replaced without --force.
        if (auto free = checkOutFolder(o.out, o.force); !free) {
            std::cerr << who << free.error().message << "\n";
            return kExitUsage;
        }
        std::error_code ec;
        std::filesystem::create_directories(o.out, ec);
        if (ec) {
            std::cerr << who << "cannot create " << o.out << ": " << ec.message() << "\n";
            return kExitFailure;
        }
    }
    if (!o.json) std::cout << parametersText(config, kUsedPrefixes, o.config_path) << std::flush;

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
        eval::StabilityParams sp;
        sp.window_s = o.window_ms * 1e-3;
        sp.skip_start_s = o.skip_start_s;
        sp.world_window_s = o.world_window_ms ? *o.world_window_ms * 1e-3 : in->optical_truth ? 1.0 : 0.1;
        eval::StabilityResult r = eval::evaluateStability(in->name, in->samples, in->truth, params, sp, o.csv);
        if (r.limiter.windows == 0) {
            std::cerr << who << spec << ": no window to score (" << r.samples << " samples accepted; the first "
                      << o.skip_start_s << " s are not scored)\n";
            return kExitFailure;
        }
        if (!r.truth && !o.quiet) {
            std::cerr << who << spec
                      << (in->truth.empty() ? ": no ground truth: only the limiter_ figures"
                                            : ": no ground truth at or after 0.5 s: only the limiter_ figures")
                      << "\n";
        }
        if (!o.out.empty()) {
            const std::string stem = (std::filesystem::path(o.out) / ("stability_" + safeFileName(r.name))).string();
            if (auto ok = plotResult(r, stem + ".png"); !ok) {
                std::cerr << who << ok.error().message << "\n";
                return kExitFailure;
            }
            if (o.csv) {
                if (auto ok = writePoseCsv(r, stem + ".csv"); !ok) {
                    std::cerr << who << ok.error().message << "\n";
                    return kExitFailure;
                }
            }
        }
        // The series are needed only for the plot and the pooled percentiles: keep those, drop the rest.
        r.pose_t_s = {};
        r.display_world_from_head = {};
        r.limiter.t_s = {};
        r.limiter.bound_deg_s = {};
        if (r.truth) {
            r.truth->t_s = {};
            r.truth->window_t_s = {};
            r.truth->bound_deg_s = {};
        }
        results.push_back(std::move(r));
        progress.add();
    }
    progress.finish();
    const eval::StabilityResult pooled = eval::poolStability(results);

    nlohmann::json inputs;
    if (auto hashed = inputsProvenance(o.inputs); !hashed) {
        std::cerr << who << hashed.error().message << "\n";
        return kExitFailure;
    } else {
        inputs = std::move(*hashed);
    }
    const nlohmann::json options = {
        {"seconds", o.seconds},
        {"start_heading_deg", o.start_heading_deg ? nlohmann::json(*o.start_heading_deg) : nlohmann::json(nullptr)},
        {"ideal", o.ideal},
        {"window_ms", o.window_ms},
        // Not "world_window_ms": that key is each input's window (null here: 1000 ms for ENU truth, else 100).
        {"world_window_option_ms", o.world_window_ms ? nlohmann::json(*o.world_window_ms) : nlohmann::json(nullptr)},
        {"skip_start_s", o.skip_start_s},
        {"csv", o.csv}};
    const nlohmann::json j =
        reportJson(results, pooled, o,
                   provenanceJson(o.identity, o.config_path, parametersJson(config, kUsedPrefixes), options, inputs));
    if (o.json) {
        std::cout << j.dump(2) << "\n";
    } else {
        printTables(results, pooled, o);
    }
    if (!o.out.empty()) {
        Expected<void> wrote = writeFileAtomic(o.out + "/results.csv", resultsCsv(j));
        if (wrote) wrote = writeFileAtomic(o.out + "/results.json", j.dump(2) + "\n");
        if (!wrote) {
            std::cerr << who << wrote.error().message << "\n";
            return kExitFailure;
        }
        if (!o.quiet) {
            std::cerr << who << "wrote results.csv, results.json and " << results.size()
                      << (o.csv ? " plots and CSVs to " : " plots to ") << o.out << "\n";
        }
    }
    return kExitOk;
}

}  // namespace riftlab::app
