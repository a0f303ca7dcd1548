#include "app/commands/eval_orientation.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/common/exit_codes.hpp"
#include "app/common/progress.hpp"
#include "app/config/config.hpp"
#include "app/eval/provenance.hpp"
#include "app/eval/read_logs.hpp"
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
};

// One log filtered and scored (on the thread that read it); an error naming the file where there is nothing to
// compare with, nothing scored (a multi-file mean would turn NaN) or a non-finite error.
Expected<FileScore> scoreLog(const tracker::log::ImuLogColumns& log, const std::string& path,
                             const tracker::FusionParams& params, double skip_start_s) {
    using tracker::log::GroundTruthFrame;
    Eigen::Quaterniond enu_from_gt = Eigen::Quaterniond::Identity();
    if (log.gt_frame == GroundTruthFrame::kWorld) {
        enu_from_gt = tracker::enuFromWorld();
    } else if (log.gt_frame == GroundTruthFrame::kNone) {
        return makeError(ErrorCode::kInvalidArgument,
                         path + ": no ground-truth orientation (gt_qw..gt_qz columns) to compare with");
    }
    const tracker::eval::OrientationRun r =
        tracker::eval::runOrientationEval(log.records(), params, enu_from_gt, 10.0, skip_start_s);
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
    return FileScore{log.name, r.errors};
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
    // The filter's parameters, with the stored magnetometer fit: the only ones it uses (others in --set are errors).
    const std::vector<std::string> used = {"fusion.", "mag_calibration."};
    auto loaded = evalConfig(o.config_path, o.sets, used, "eval orientation");
    if (!loaded) {
        std::cerr << "riftlab eval orientation: " << loaded.error().message << "\n";
        return kExitUsage;
    }
    const AppConfig& config = *loaded;
    if (!o.json) std::cout << parametersText(config, used, o.config_path);
    const FusionParams params = eval::paramsForCorrection(c, trackerParams(config).fusion);

    std::vector<eval::OrientationErrors> per_file;
    std::vector<std::string> names;
    Progress progress("eval orientation", static_cast<std::int64_t>(o.files.size()),
                      {.quiet = o.quiet || o.files.size() < 2, .unit = "files"});
    // Read, filtered and scored on every core, taken in order (the first error is that of the first bad file).
    const auto scores = readLogs<FileScore>(
        o.files, [&params, &o](tracker::log::ImuLogColumns log, const std::string& path) -> Expected<FileScore> {
            if (o.start_before_movement_s) {
                if (auto cut = tracker::log::startBeforeFirstMovement(log, *o.start_before_movement_s); !cut) {
                    return makeError(cut.error().code, path + ": --start-before-movement: " + cut.error().message);
                }
            }
            return scoreLog(log, path, params, o.skip_start_s);
        });
    for (std::size_t i = 0; i < o.files.size(); ++i) {
        auto score = scores->next();
        if (!score) {
            std::cerr << "riftlab eval orientation: " << score.error().message << "\n";
            return kExitFailure;
        }
        per_file.push_back(score->errors);
        names.push_back(score->name);
        progress.add();
    }
    const eval::OrientationErrors mean = eval::meanErrors(per_file);

    if (o.json) {
        nlohmann::json j;
        j["files"] = nlohmann::json::array();
        for (std::size_t i = 0; i < per_file.size(); ++i) {
            nlohmann::json f = toJson(per_file[i]);
            f["name"] = names[i];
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
             o.start_before_movement_s ? nlohmann::json(*o.start_before_movement_s) : nlohmann::json(nullptr)}};
        j["provenance"] = provenanceJson(o.identity, o.config_path, parametersJson(config, used), options, *inputs);
        std::cout << j.dump(2) << "\n";
        return kExitOk;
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
    return kExitOk;
}

}  // namespace riftlab::app
