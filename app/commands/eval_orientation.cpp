#include "app/commands/eval_orientation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/common/atomic_file.hpp"
#include "app/common/exit_codes.hpp"
#include "app/common/progress.hpp"
#include "app/config/config.hpp"
#include "app/eval/provenance.hpp"
#include "app/eval/read_logs.hpp"
#include "app/plot/png_plot.hpp"
#include "tracker/eval/orientation_eval.hpp"
#include "tracker/log/imu_log.hpp"
#include "tracker/log/log_cut.hpp"

namespace riftlab::app {

namespace {

nlohmann::json toJson(const tracker::eval::OrientationErrors& e) {
    auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
    return {{"total_deg", num(e.total_deg)},
            {"heading_deg", num(e.heading_deg)},
            {"inclination_deg", num(e.inclination_deg)},
            {"total_heading_aligned_deg", num(e.total_heading_aligned_deg)},
            {"samples", e.samples}};
}

void printRow(const std::string& name, const tracker::eval::OrientationErrors& e) {
    std::printf("%-44s %9.3f %11.3f %15.3f %17.3f %9ld\n", name.c_str(), e.total_deg, e.heading_deg, e.inclination_deg,
                e.total_heading_aligned_deg, e.samples);
}

struct FileScore {
    std::string name;
    tracker::eval::OrientationErrors errors;
    tracker::eval::OrientationSeries series;  // with --out only
    double display_err_rms_deg = 0.0;         // RMS of series.display_err_deg (with --out)
};

// One log filtered and scored (on the thread that read it); an error naming the file where there is nothing to
// compare with, nothing scored (a multi-file mean would turn NaN) or a non-finite error.
Expected<FileScore> scoreLog(const tracker::log::ImuLogColumns& log, const std::string& path,
                             const tracker::FusionParams& params, double skip_start_s, bool series,
                             const tracker::DisplayParams& display) {
    using tracker::log::GroundTruthFrame;
    Eigen::Quaterniond enu_from_gt = Eigen::Quaterniond::Identity();
    if (log.gt_frame == GroundTruthFrame::kWorld) {
        enu_from_gt = tracker::enuFromWorld();
    } else if (log.gt_frame == GroundTruthFrame::kNone) {
        return makeError(ErrorCode::kInvalidArgument,
                         path + ": no ground-truth orientation (gt_qw..gt_qz columns) to compare with");
    }
    const tracker::eval::OrientationRun r =
        tracker::eval::runOrientationEval(log.records(), params, enu_from_gt, 10.0, skip_start_s, series, display);
    if (r.errors.samples == 0) {
        return makeError(ErrorCode::kInvalidArgument, path + ": no movement samples with ground truth to score (" +
                                                          std::to_string(log.size()) + " samples in the log" +
                                                          (skip_start_s > 0.0 ? ", after --skip-start-s" : "") + ")");
    }
    if (!std::isfinite(r.errors.total_deg) || !std::isfinite(r.errors.heading_deg) ||
        !std::isfinite(r.errors.inclination_deg)) {
        return makeError(ErrorCode::kInvalidArgument,
                         path + ": the error is not finite (the log holds values the filter cannot use)");
    }
    double sq = 0.0;
    for (float e : r.series.display_err_deg) sq += static_cast<double>(e) * e;
    const double rms =
        r.series.display_err_deg.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(r.series.display_err_deg.size()));
    return FileScore{log.name, r.errors, r.series, rms};
}

std::string safeFileName(const std::string& name) {
    std::string s;
    for (char c : name) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
    return s;
}

// Bins of the plot width, each keeping its largest value (a short excursion stays visible).
plot::Series binnedMax(const std::string& label, int colour, const std::vector<double>& t,
                       const std::vector<float>& y) {
    plot::Series s{label, {}, {}, plot::seriesColour(colour)};
    const std::size_t n = t.size(), bins = std::min<std::size_t>(n, 1500);
    for (std::size_t b = 0; b < bins; ++b) {
        const std::size_t lo = b * n / bins, hi = std::max(lo + 1, (b + 1) * n / bins);
        float m = y[lo];
        for (std::size_t i = lo; i < hi; ++i) m = std::max(m, y[i]);
        s.x.push_back(t[lo]);
        s.y.push_back(m);
    }
    return s;
}

// One file's plot, two panels of one width over the same time axis: the absolute error (the filter's estimate: the
// search for north, drift corrections, steps and all) above, the displayed error (what the wearer sees, heading
// aligned) below, each with its own scale (the displayed error is often much the smaller).
Expected<void> plotErrors(const FileScore& f, const std::string& path) {
    const auto& s = f.series;
    const auto panel = [&](const std::string& label, int colour, const std::vector<float>& y, const std::string& title,
                           const std::string& y_label) {
        float m = 0.0f;
        for (float x : y) m = std::isfinite(x) ? std::max(m, x) : m;
        plot::Panel p{{binnedMax(label, colour, s.t_s, y)}, {}};
        p.options.title = title;
        p.options.x_label = "time since the first sample [s]";
        p.options.y_label = y_label;
        p.options.y_min = 0.0;
        p.options.y_max = std::max(0.1, 1.1 * static_cast<double>(m));
        return p;
    };
    char abs_label[160], disp_label[160];
    std::snprintf(abs_label, sizeof abs_label, "absolute error [deg] (max per column): RMSE %.3f", f.errors.total_deg);
    std::snprintf(disp_label, sizeof disp_label, "displayed error [deg], heading aligned (max per column): RMSE %.3f",
                  f.display_err_rms_deg);
    return plot::writeStackedLinePlots(
        path, {panel("absolute error (the filter's estimate)", 0, s.absolute_err_deg,
                     f.name + ": the filter's estimate against the truth (movement samples scored)", abs_label),
               panel("displayed error (what the wearer sees)", 1, s.display_err_deg,
                     "the display orientation against the truth, heading aligned", disp_label)});
    // a temp file renamed once complete (atomic_file)
}

}  // namespace

int runEvalOrientation(const EvalOrientationOptions& o) {
    using namespace riftlab::tracker;
    eval::Correction c = o.mag == "off" ? eval::Correction::kTilt : eval::Correction::kTiltYaw;
    if (o.correction == "none")
        c = eval::Correction::kNone;
    else if (o.correction == "tilt")
        c = eval::Correction::kTilt;
    else if (o.correction == "tilt+yaw")
        c = eval::Correction::kTiltYaw;
    if (o.mag == "off" && c == eval::Correction::kTiltYaw) {
        std::cerr << "riftlab eval orientation: --correction tilt+yaw needs the magnetometer (drop --mag off)\n";
        return kExitUsage;
    }
    // The filter's parameters, with the stored magnetometer fit: the only ones it uses (others in --set are errors);
    // with --out also the display's (the displayed error of the plots).
    std::vector<std::string> used = {"fusion.", "mag_calibration."};
    const bool write = !o.out.empty();
    if (write) used.push_back("display.");
    auto loaded = evalConfig(o.config_path, o.sets, used, "eval orientation");
    if (!loaded) {
        std::cerr << "riftlab eval orientation: " << loaded.error().message << "\n";
        return kExitUsage;
    }
    const AppConfig& config = *loaded;
    if (!o.json) std::cout << parametersText(config, used, o.config_path);
    const FusionParams params = eval::paramsForCorrection(c, trackerParams(config).fusion);
    const DisplayParams display = trackerParams(config).display;
    if (write) {
        if (auto free = checkOutFolder(o.out, o.force); !free) {  // before anything is written
            std::cerr << "riftlab eval orientation: " << free.error().message << "\n";
            return kExitUsage;
        }
    }

    std::vector<eval::OrientationErrors> per_file;
    std::vector<std::string> names, pngs;
    std::vector<double> display_rms;
    Progress progress("eval orientation", static_cast<std::int64_t>(o.files.size()),
                      {.quiet = o.quiet || o.files.size() < 2, .unit = "files"});
    // Read, filtered and scored on every core, taken in order (the first error is that of the first bad file).
    const auto scores = readLogs<FileScore>(
        o.files,
        [&params, &o, write, &display](tracker::log::ImuLogColumns log,
                                       const std::string& path) -> Expected<FileScore> {
            if (o.start_before_movement_s) {
                if (auto cut = tracker::log::startBeforeFirstMovement(log, *o.start_before_movement_s); !cut) {
                    return makeError(cut.error().code, path + ": --start-before-movement: " + cut.error().message);
                }
            }
            return scoreLog(log, path, params, o.skip_start_s, write, display);
        });
    for (std::size_t i = 0; i < o.files.size(); ++i) {
        auto score = scores->next();
        if (!score) {
            std::cerr << "riftlab eval orientation: " << score.error().message << "\n";
            return kExitFailure;
        }
        per_file.push_back(score->errors);
        names.push_back(score->name);
        if (write) {
            std::error_code ec;
            std::filesystem::create_directories(o.out, ec);
            if (ec) {
                std::cerr << "riftlab eval orientation: cannot create " << o.out << ": " << ec.message() << "\n";
                return kExitFailure;
            }
            const std::string png = o.out + "/orientation_error_" + safeFileName(score->name) + ".png";
            if (auto ok = plotErrors(*score, png); !ok) {
                std::cerr << "riftlab eval orientation: " << ok.error().message << "\n";
                return kExitFailure;
            }
            pngs.push_back(png);
            display_rms.push_back(score->display_err_rms_deg);
        }
        progress.add();
    }
    const eval::OrientationErrors mean = eval::meanErrors(per_file);

    if (o.json || write) {
        nlohmann::json j;
        j["files"] = nlohmann::json::array();
        for (std::size_t i = 0; i < per_file.size(); ++i) {
            nlohmann::json f = toJson(per_file[i]);
            f["name"] = names[i];
            if (write) {
                f["plot"] = pngs[i];
                f["display_error_rms_deg"] = display_rms[i];
            }
            j["files"].push_back(f);
        }
        j["mean"] = toJson(mean);
        j["mag"] = c == eval::Correction::kTiltYaw ? "on" : "off";
        j["correction"] = c == eval::Correction::kNone ? "none" : c == eval::Correction::kTilt ? "tilt" : "tilt+yaw";
        if (o.start_before_movement_s) j["start_before_movement_s"] = *o.start_before_movement_s;
        j["skip_start_s"] = o.skip_start_s;
        auto inputs = inputsJson(o.files);
        if (!inputs) {
            std::cerr << "riftlab eval orientation: " << inputs.error().message << "\n";
            return kExitFailure;
        }
        const nlohmann::json options = {
            {"mag", j["mag"]},
            {"correction", j["correction"]},
            {"skip_start_s", o.skip_start_s},
            {"start_before_movement_s",
             o.start_before_movement_s ? nlohmann::json(*o.start_before_movement_s) : nlohmann::json(nullptr)},
            {"out", write ? nlohmann::json(o.out) : nlohmann::json(nullptr)}};
        j["provenance"] = provenanceJson(o.identity, o.config_path, parametersJson(config, used), options, *inputs);
        if (write) {
            if (auto ok = writeFileAtomic(o.out + "/results.json", j.dump(2) + "\n"); !ok) {
                std::cerr << "riftlab eval orientation: " << ok.error().message << "\n";
                return kExitFailure;
            }
        }
        if (o.json) {
            std::cout << j.dump(2) << "\n";
            return kExitOk;
        }
    }
    std::printf("orientation RMSE over movement samples, deg (correction %s", c == eval::Correction::kNone ? "none"
                                                                              : c == eval::Correction::kTilt
                                                                                  ? "tilt"
                                                                                  : "tilt+yaw");
    if (o.start_before_movement_s) {
        std::printf("; logs cut to start %g s before the first movement, time re-zeroed", *o.start_before_movement_s);
    }
    if (o.skip_start_s > 0.0) std::printf("; the first %g s of each log not scored", o.skip_start_s);
    std::printf(")\n");
    std::printf("%-44s %9s %11s %15s %17s %9s\n", "file", "total", "heading", "inclination", "total_aligned",
                "samples");
    for (std::size_t i = 0; i < per_file.size(); ++i) printRow(names[i], per_file[i]);
    printRow("mean", mean);
    if (write)
        std::printf("wrote %s/results.json and %zu error plot(s) (orientation_error_NAME.png)\n", o.out.c_str(),
                    pngs.size());
    return kExitOk;
}

}  // namespace riftlab::app
