#include "app/commands/eval_position.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/common/atomic_file.hpp"
#include "app/common/exit_codes.hpp"
#include "app/config/config.hpp"
#include "app/eval/provenance.hpp"
#include "app/eval/read_logs.hpp"
#include "app/plot/png_plot.hpp"
#include "tracker/eval/position_eval.hpp"
#include "tracker/log/imu_log.hpp"

namespace riftlab::app {

namespace {

namespace eval = tracker::eval;

// Reads and scores every file; an exit code other than kExitOk after a message on stderr.
int scoreFiles(const EvalPositionOptions& o, const AppConfig& config, std::vector<eval::PositionEvalResult>& results) {
    const auto logs = readLogs(o.files, 1);
    for (const std::string& f : o.files) {
        auto log = logs->next();
        if (!log) {
            std::cerr << "riftlab eval position: " << log.error().message << "\n";
            return kExitFailure;
        }
        const std::vector<tracker::ImuSample> samples = log->samples();
        std::vector<std::optional<Eigen::Vector3d>> gt;
        gt.reserve(log->size());
        bool any_gt = false;
        for (std::size_t i = 0; i < log->size(); ++i) {
            gt.push_back(log->gtPosition(i));
            any_gt = any_gt || gt.back().has_value();
        }
        if (!any_gt) {
            std::cerr << "riftlab eval position: " << f
                      << " has no ground-truth position (gt_px, gt_py, gt_pz); use a log from `riftlab sim`\n";
            return kExitFailure;
        }
        eval::PositionEvalParams pp;
        const tracker::TrackerParams tp = trackerParams(config);
        pp.fusion = tp.fusion;
        pp.torso = tp.torso;
        pp.neck = tp.neck;
        if (log->mag_unit != "gauss") pp.fusion.mag_enabled = false;
        results.push_back(eval::evaluatePosition(log->name, samples, gt, pp));
        const auto& r = results.back();
        if (r.t_s.empty() || !std::isfinite(r.double_integration_error_m) || !std::isfinite(r.kinematic_error_m)) {
            std::cerr << "riftlab eval position: " << f << ": "
                      << (r.t_s.empty() ? "no samples to score" : "the error is not finite") << "\n";
            return kExitFailure;
        }
    }
    return kExitOk;
}

void printResults(const EvalPositionOptions& o, const std::vector<eval::PositionEvalResult>& results,
                  const nlohmann::json& provenance) {
    if (o.json) {
        nlohmann::json j;
        j["provenance"] = provenance;
        j["files"] = nlohmann::json::array();
        for (const auto& r : results) {
            j["files"].push_back({{"name", r.name},
                                  {"seconds", r.seconds},
                                  {"double_integration_error_m", r.double_integration_error_m},
                                  {"kinematic_error_m", r.kinematic_error_m}});
        }
        std::cout << j.dump() << "\n";
    } else {
        std::cout << std::left << std::setw(28) << "file" << std::right << std::setw(10) << "seconds" << std::setw(26)
                  << "double integration [m]" << std::setw(16) << "kinematic [m]" << std::setw(20)
                  << "kinematic max [m]"
                  << "\n";
        for (const auto& r : results) {
            std::cout << std::left << std::setw(28) << r.name << std::right << std::fixed << std::setprecision(2)
                      << std::setw(10) << r.seconds << std::setw(26) << r.double_integration_error_m << std::setw(16)
                      << std::setprecision(3) << r.kinematic_error_m << std::setw(20) << r.kinematic_max_error_m
                      << "\n";
        }
    }
}

int writeFiles(const EvalPositionOptions& o, const std::vector<eval::PositionEvalResult>& results) {
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) {
        std::cerr << "riftlab eval position: cannot create " << o.out << ": " << ec.message() << "\n";
        return kExitFailure;
    }
    for (const auto& r : results) {
        const std::string stem = o.out + "/fig11_position_error_" + r.name;
        std::ostringstream csv;
        csv << "t_s,double_integration_error_m,kinematic_error_m\n";
        for (std::size_t i = 0; i < r.t_s.size(); ++i) {
            csv << r.t_s[i] << "," << r.double_integration_m[i] << "," << r.kinematic_m[i] << "\n";
        }
        plot::Series di{"double integration", r.t_s, r.double_integration_m, plot::seriesColour(3)};
        plot::Series km{"kinematic (torso) model", r.t_s, r.kinematic_m, plot::seriesColour(0)};
        plot::PlotOptions po;
        po.title = "Position error (" + r.name + ")";
        po.x_label = "time [s]";
        po.y_label = "error [m] (log)";
        po.legend_bottom = true;
        po.log_y = true;
        po.y_min = 1e-3;
        po.y_max = std::max(1.0, std::pow(10.0, std::ceil(std::log10(std::max(1e-3, r.double_integration_error_m)))));
        Expected<void> w = plot::writeLinePlot(stem + ".png", {di, km}, po);
        if (w) w = writeFileAtomic(stem + ".csv", csv.str());
        if (!w) {
            std::cerr << "riftlab eval position: " << w.error().message << "\n";
            return kExitFailure;
        }
        if (!o.json) std::cout << "wrote " << stem << ".csv/.png\n";
    }
    return kExitOk;
}

}  // namespace

int runEvalPosition(const EvalPositionOptions& o) {
    const std::vector<std::string> used = {"fusion.", "mag_calibration.", "torso.", "neck."};
    auto config = evalConfig(o.config_path, o.sets, used, "eval position");
    if (!config) {
        std::cerr << "riftlab eval position: " << config.error().message << "\n";
        return kExitUsage;
    }
    std::vector<eval::PositionEvalResult> results;
    if (const int rc = scoreFiles(o, *config, results); rc != kExitOk) return rc;
    nlohmann::json inputs;
    if (const int rc = checkOutAndHashInputs("riftlab eval position: ", !o.no_files, o.out, o.force, o.files, inputs);
        rc != kExitOk)
        return rc;
    if (!o.json) std::cout << parametersText(*config, used, o.config_path);
    const nlohmann::json provenance =
        provenanceJson(o.identity, o.config_path, parametersJson(*config, used), nlohmann::json::object(), inputs);
    printResults(o, results, provenance);
    if (o.no_files) return kExitOk;
    return writeFiles(o, results);
}

}  // namespace riftlab::app
