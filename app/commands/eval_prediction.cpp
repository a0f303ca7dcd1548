#include "app/commands/eval_prediction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "app/common/atomic_file.hpp"
#include "app/common/exit_codes.hpp"
#include "app/common/progress.hpp"
#include "app/config/config.hpp"
#include "app/eval/parallel_eval.hpp"
#include "app/eval/provenance.hpp"
#include "app/eval/read_logs.hpp"
#include "app/plot/png_plot.hpp"
#include "tracker/eval/prediction_eval.hpp"
#include "tracker/log/imu_log.hpp"

namespace riftlab::app {

namespace {

namespace eval = tracker::eval;

// Pooled errors below the bin of this rank (of those so far) are dropped after each file: over the BROAD files, in
// either order, the p99 then needs no second pass at 0.9 (at 0.98 it needed one).
constexpr double kTailMargin = 0.9;

// The 3-s window of the series where the unpredicted error is largest on average (the most motion).
std::size_t busiestWindow(const eval::PredictionSeries& s, std::size_t none_index, double window_s) {
    const auto& t = s.t_s;
    const auto& e = s.error_deg[none_index];
    std::size_t best = 0, j = 0;
    double sum = 0, best_sum = -1;
    for (std::size_t i = 0; i < t.size(); ++i) {
        while (j < t.size() && t[j] < t[i] + window_s) {
            sum += std::isfinite(e[j]) ? e[j] : 0.0;
            ++j;
        }
        if (j == t.size() && t.back() - t[i] < window_s) break;
        if (sum > best_sum) {
            best_sum = sum;
            best = i;
        }
        sum -= std::isfinite(e[i]) ? e[i] : 0.0;
    }
    return best;
}

// The parameters eval prediction uses: the predictors' and the filter's (whose later estimate is the truth), with
// the stored magnetometer fit.
const std::vector<std::string> kUsedPrefixes = {"prediction.", "fusion.", "mag_calibration."};

struct Setup {
    std::vector<eval::PredictorConfig> configs;
    eval::PredictionEvalParams ep;
    AppConfig config;              // --config, then --set
    tracker::FusionParams fusion;  // the filter's, from the config (with its stored magnetometer fit)
};

// The predictors and the evaluation's parameters from the options; kExitUsage after a message when one is wrong.
int setUp(const EvalPredictionOptions& o, Setup& s) {
    auto loaded = evalConfig(o.config_path, o.sets, kUsedPrefixes, "eval prediction");
    if (!loaded) {
        std::cerr << "riftlab eval prediction: " << loaded.error().message << "\n";
        return kExitUsage;
    }
    s.config = *loaded;
    const AppConfig& config = s.config;
    s.fusion = trackerParams(config).fusion;
    for (const std::string& n : o.predictors) {
        const auto kind = tracker::predictorFromName(n);
        if (!kind) {
            std::cerr << "riftlab eval prediction: unknown predictor '" << n
                      << "' (use none, velocity, acceleration, adaptive)\n";
            return kExitUsage;
        }
        tracker::PredictionParams p = config.prediction;  // the defaults, or --set
        p.kind = *kind;
        s.configs.push_back({n, p});
    }
    s.ep.horizons_s.clear();
    for (double h : o.horizons_ms) {
        if (!(h > 0.0) || h > 1000.0) {
            std::cerr << "riftlab eval prediction: horizons must be in (0, 1000] ms\n";
            return kExitUsage;
        }
        // The predictor clamps to its limit: a longer horizon would be scored as a shorter one under its name.
        if (h * 1e-3 > config.prediction.max_horizon_s * (1.0 + 1e-12)) {
            std::cerr << "riftlab eval prediction: --horizon-ms " << h << " is over prediction.max_horizon_s ("
                      << config.prediction.max_horizon_s * 1e3
                      << " ms), to which the predictor clamps it: shorten the horizon or raise the limit (--set "
                         "prediction.max_horizon_s=S, at most 1 s)\n";
            return kExitUsage;
        }
        s.ep.horizons_s.push_back(h * 1e-3);
    }
    s.ep.movement_only = o.movement_only;
    s.ep.skip_start_s = o.skip_start_s;
    s.ep.rest_speed_rad_s = o.rest_speed_rad_s;
    return kExitOk;
}

// A log whose samples are further apart than half the shortest horizon (fewer than two per horizon: a 1 Hz log,
// t_s written in ms, a decimated file) is scored, but the figures say little: a warning on stderr with the rate.
void warnImplausibleRate(const eval::OrientationTrack& track, const std::vector<double>& horizons_s) {
    const auto& t = track.samples.t_s;
    if (t.size() < 2 || horizons_s.empty()) return;
    std::vector<double> dt(t.size() - 1);
    for (std::size_t i = 1; i < t.size(); ++i) dt[i - 1] = t[i] - t[i - 1];
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    const double median_dt = dt[dt.size() / 2];
    const double shortest = *std::min_element(horizons_s.begin(), horizons_s.end());
    if (!(median_dt > 0.5 * shortest)) return;
    std::cerr << "riftlab eval prediction: warning: " << track.name << ": median sample rate " << 1.0 / median_dt
              << " Hz (one sample every " << median_dt * 1e3 << " ms) is implausible for a " << shortest * 1e3
              << " ms horizon (fewer than 2 samples per horizon; t_s in ms instead of s?)\n";
}

struct FileResults {
    std::string name;
    std::vector<eval::PredictionResult> results;
};

struct Pass {
    std::vector<eval::PredictionResult> results;
    std::vector<std::uint32_t> floors;  // empty when the p99 is exact, else the floors of a second pass
    std::vector<FileResults> per_file;  // the first pass only: each file alone (exact)
};

struct FirstFile {
    eval::PredictionSeries series;  // Fig. 9: the first file at the first horizon
    std::string name;
};

// One pass over the files: read and filtered on a worker thread, a file or two ahead of this loop, which evaluates
// them in order (the predictors in groups on every core) and keeps no track, so memory is bounded by a few files.
// The pooled errors keep only their upper tail (PredictionEvaluator's tail_margin) unless `floors` are given.
std::optional<Pass> runPass(const EvalPredictionOptions& o, const Setup& s, const std::vector<std::uint32_t>& floors,
                            bool first_pass, FirstFile& first, double& eval_s) {
    const std::size_t nfiles = o.files.size();
    ParallelPredictionEvaluator ev(s.configs, s.ep, floors.empty() ? kTailMargin : 0.0, floors);
    Progress progress("reading and filtering", static_cast<std::int64_t>(nfiles),
                      {.quiet = nfiles < 2 || !first_pass, .unit = "files"});
    const auto filtered = readLogs<eval::OrientationTrack>(
        o.files,
        [&s](tracker::log::ImuLogColumns log, const std::string&) -> Expected<eval::OrientationTrack> {
            return filterLog(std::move(log), s.fusion);
        },
        1, 2, true);
    std::vector<FileResults> per_file;
    for (std::size_t i = 0; i < nfiles; ++i) {
        auto track = filtered->next();
        if (!track) {
            std::cerr << "riftlab eval prediction: " << track.error().message << "\n";
            return std::nullopt;
        }
        if (first_pass) warnImplausibleRate(track.value(), s.ep.horizons_s);
        const auto t0 = std::chrono::steady_clock::now();
        ev.add(track.value());
        if (first_pass) {
            ParallelPredictionEvaluator one(s.configs, s.ep);  // keeps every error: exact
            one.add(track.value());
            per_file.push_back({o.files[i], one.results()});
        }
        eval_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (i == 0 && first_pass) {
            first.name = track.value().name;
            if (!o.no_files)
                first.series = eval::predictionErrorSeries(track.value(), s.configs, s.ep.horizons_s.front());
        }
        progress.add();
    }
    progress.finish();
    const auto t0 = std::chrono::steady_clock::now();
    Pass pass{ev.results(), {}, std::move(per_file)};
    eval_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!ev.exact()) pass.floors = ev.p99Floors();
    return pass;
}

// An evaluation over nothing is no result (a table of 0.0000 would read as a perfect score), and a non-finite
// figure means an input the checks let through: both are errors, before anything is printed.
int checkResults(const EvalPredictionOptions& o, const eval::PredictionEvalParams& ep,
                 const std::vector<eval::PredictionResult>& results) {
    for (const auto& r : results) {
        if (r.count == 0) {
            std::cerr << "riftlab eval prediction: no samples to score for " << r.predictor << " at "
                      << r.horizon_s * 1e3 << " ms (the logs are empty, too short for the horizon and the "
                      << o.skip_start_s << " s start-up" << (ep.movement_only ? ", or have no movement samples" : "")
                      << ")\n";
            return kExitFailure;
        }
        if (!std::isfinite(r.mean_deg) || !std::isfinite(r.p99_deg) || !std::isfinite(r.worst_deg)) {
            std::cerr << "riftlab eval prediction: the error of " << r.predictor << " at " << r.horizon_s * 1e3
                      << " ms is not finite (mean " << r.mean_deg << "): the input holds values the filter "
                      << "cannot use\n";
            return kExitFailure;
        }
    }
    return kExitOk;
}

nlohmann::json resultsJson(const std::vector<eval::PredictionResult>& results) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& r : results) {
        const double ms = r.horizon_s * 1e3;
        nlohmann::json e;
        e["predictor"] = r.predictor;
        if (std::abs(ms - std::round(ms)) < 1e-9)
            e["horizon_ms"] = static_cast<long>(std::lround(ms));
        else
            e["horizon_ms"] = ms;
        e["mean_deg"] = r.mean_deg;
        e["p99_deg"] = r.p99_deg;
        e["worst_deg"] = r.worst_deg;
        e["rest_jitter_deg"] = r.rest_jitter_deg;
        e["count"] = r.count;
        a.push_back(e);
    }
    return a;
}

// Everything a run produced and what made it: provenance, the pooled figures ("results"), each file's ("files").
nlohmann::json reportJson(const nlohmann::json& provenance, const std::vector<eval::PredictionResult>& pooled,
                          const std::vector<FileResults>& per_file) {
    nlohmann::json j;
    j["provenance"] = provenance;
    j["results"] = resultsJson(pooled);
    j["files"] = nlohmann::json::array();
    for (const auto& f : per_file) j["files"].push_back({{"name", f.name}, {"results", resultsJson(f.results)}});
    return j;
}

void printTable(const std::vector<eval::PredictionResult>& results) {
    std::cout << std::left << std::setw(14) << "predictor" << std::right << std::setw(8) << "h [ms]" << std::setw(11)
              << "mean [deg]" << std::setw(10) << "p99 [deg]" << std::setw(12) << "worst [deg]" << std::setw(13)
              << "jitter [deg]" << std::setw(10) << "samples"
              << "\n";
    for (const auto& r : results) {
        std::cout << std::left << std::setw(14) << r.predictor << std::right << std::fixed << std::setprecision(0)
                  << std::setw(8) << r.horizon_s * 1e3 << std::setprecision(4) << std::setw(11) << r.mean_deg
                  << std::setw(10) << r.p99_deg << std::setw(12) << r.worst_deg << std::setw(13) << r.rest_jitter_deg
                  << std::setw(10) << r.count << "\n";
    }
    std::cout << std::defaultfloat;
}

void printResults(const EvalPredictionOptions& o, const Setup& s, const nlohmann::json& report,
                  const std::vector<eval::PredictionResult>& results, const std::vector<FileResults>& per_file,
                  double eval_s) {
    if (o.json) {
        std::cout << report.dump() << "\n";
        return;
    }
    std::cout << parametersText(s.config, kUsedPrefixes, o.config_path);
    std::cout << "prediction error, pooled over " << o.files.size() << " file(s); truth = the filter's own "
              << "estimate at t + horizon" << (s.ep.movement_only ? "; movement samples only" : "") << "\n";
    printTable(results);
    if (per_file.size() > 1) {
        for (const auto& f : per_file) {
            std::cout << "file " << f.name << "\n";
            printTable(f.results);
        }
    }
    std::cout << "evaluation time: " << eval_s << " s\n";
}

// results.csv, and Fig. 9: the error over the busiest window of the first file at the first horizon (CSV and PNG).
int writeFiles(const EvalPredictionOptions& o, const Setup& s, const std::vector<eval::PredictionResult>& results,
               const std::vector<FileResults>& per_file, const nlohmann::json& report, const FirstFile& first) {
    const auto& configs = s.configs;
    const auto& series = first.series;
    const double h = s.ep.horizons_s.front();
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) {
        std::cerr << "riftlab eval prediction: cannot create " << o.out << ": " << ec.message() << "\n";
        return kExitFailure;
    }
    // The provenance on the first line (one JSON object after "# provenance "), then the pooled rows and each file's.
    std::ostringstream results_csv;
    results_csv << "# provenance " << report.at("provenance").dump() << "\n";
    results_csv << "file,predictor,horizon_ms,mean_deg,p99_deg,worst_deg,rest_jitter_deg,count,rest_count\n";
    const auto rows = [&results_csv](const std::string& file, const std::vector<eval::PredictionResult>& rs) {
        for (const auto& r : rs) {
            results_csv << file << "," << r.predictor << "," << r.horizon_s * 1e3 << "," << r.mean_deg << ","
                        << r.p99_deg << "," << r.worst_deg << "," << r.rest_jitter_deg << "," << r.count << ","
                        << r.rest_count << "\n";
        }
    };
    rows("pooled", results);
    for (const auto& f : per_file) rows(f.name, f.results);
    // Fig. 9: error over a 3-s window of the first file at the first horizon.
    std::size_t none_index = 0;
    for (std::size_t k = 0; k < configs.size(); ++k)
        if (configs[k].params.kind == tracker::PredictorKind::kNone) none_index = k;
    const std::size_t start = series.t_s.empty() ? 0 : busiestWindow(series, none_index, o.plot_window_s);
    std::ostringstream stem;
    stem << o.out << "/fig9_prediction_error_" << std::lround(h * 1e3) << "ms";
    std::ostringstream csv;
    csv << "t_s";
    for (const auto& c : configs) csv << "," << c.name << "_deg";
    csv << "\n";
    std::vector<plot::Series> ps(configs.size());
    for (std::size_t k = 0; k < configs.size(); ++k) {
        ps[k].label = configs[k].name;
        ps[k].rgb = plot::seriesColour(static_cast<int>(k));
    }
    const double t_start = series.t_s.empty() ? 0.0 : series.t_s[start];
    for (std::size_t i = start; i < series.t_s.size() && series.t_s[i] <= t_start + o.plot_window_s; ++i) {
        csv << series.t_s[i] - t_start;
        for (std::size_t k = 0; k < configs.size(); ++k) {
            csv << "," << series.error_deg[k][i];
            ps[k].x.push_back(series.t_s[i] - t_start);
            ps[k].y.push_back(series.error_deg[k][i]);
        }
        csv << "\n";
    }
    plot::PlotOptions po;
    std::ostringstream title;
    title << "Prediction error, " << std::lround(h * 1e3) << " ms interval (" << first.name
          << ", from t = " << std::fixed << std::setprecision(1) << t_start << " s)";
    po.title = title.str();
    po.x_label = "time [s]";
    po.y_label = "error [deg]";
    // The plot first: it refuses a window with nothing to draw before any file is replaced.
    Expected<void> wrote = plot::writeLinePlot(stem.str() + ".png", ps, po);
    if (wrote) wrote = writeFileAtomic(stem.str() + ".csv", csv.str());
    if (wrote) wrote = writeFileAtomic(o.out + "/results.csv", results_csv.str());
    if (wrote) wrote = writeFileAtomic(o.out + "/results.json", report.dump(2) + "\n");
    if (!wrote) {
        std::cerr << "riftlab eval prediction: " << wrote.error().message << "\n";
        return kExitFailure;
    }
    if (!o.json) std::cout << "wrote " << o.out << "/results.csv, results.json, " << stem.str() << ".csv/.png\n";
    return kExitOk;
}

}  // namespace

int runEvalPrediction(const EvalPredictionOptions& o) {
    Setup s;
    if (const int rc = setUp(o, s); rc != kExitOk) return rc;
    FirstFile first;
    double eval_s = 0.0;
    auto pass = runPass(o, s, {}, true, first, eval_s);
    if (!pass) return kExitFailure;
    const std::vector<FileResults> first_pass_files = std::move(pass->per_file);
    if (!pass->floors.empty()) {
        // The tail proved too little for an exact p99: the files once more, with exact floors.
        const std::vector<std::uint32_t> floors = pass->floors;
        pass = runPass(o, s, floors, false, first, eval_s);
        if (!pass) return kExitFailure;
    }
    const std::vector<eval::PredictionResult> results = std::move(pass->results);
    if (const int rc = checkResults(o, s.ep, results); rc != kExitOk) return rc;
    const bool write = !o.no_files && !o.files.empty();
    nlohmann::json inputs;
    if (const int rc = checkOutAndHashInputs("riftlab eval prediction: ", write, o.out, o.force, o.files, inputs);
        rc != kExitOk)
        return rc;
    const nlohmann::json options = {{"horizons_ms", o.horizons_ms},     {"predictors", o.predictors},
                                    {"skip_start_s", o.skip_start_s},   {"rest_speed_rad_s", o.rest_speed_rad_s},
                                    {"movement_only", o.movement_only}, {"plot_window_s", o.plot_window_s}};
    const nlohmann::json report =
        reportJson(provenanceJson(o.identity, o.config_path, parametersJson(s.config, kUsedPrefixes), options, inputs),
                   results, first_pass_files);
    printResults(o, s, report, results, first_pass_files, eval_s);
    if (!write) return kExitOk;
    return writeFiles(o, s, results, first_pass_files, report, first);
}

}  // namespace riftlab::app
