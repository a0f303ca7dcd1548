#include "app/ui/replay_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tracker/fusion/fusion.hpp"
#include "tracker/units.hpp"

namespace riftlab::app::ui {

Expected<void> ReplayPanel::load(const std::string& path, const AppConfig& config) {
    Expected<tracker::log::ImuLog> log = tracker::log::readImuLog(path);
    if (!log) return log.error();
    if (log->records.empty()) return makeError(ErrorCode::kParse, path + ": the log holds no samples");
    log_ = std::move(*log);
    path_ = path;
    t_s_.clear();
    world_from_head_.clear();
    speed_deg_s_.clear();
    tracker::Fusion fusion(config.fusion);
    const std::size_t n = log_.records.size();
    const std::size_t decimate = std::max<std::size_t>(1, n / 2000);
    t_s_.reserve(n);
    world_from_head_.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        fusion.update(log_.records[i].sample);
        t_s_.push_back(log_.records[i].sample.t_s);
        world_from_head_.push_back(fusion.worldFromImu());
        if (i % decimate == 0) {
            speed_deg_s_.push_back(static_cast<float>(fusion.angularVelocityImu().norm() * kRadToDeg));
        }
    }
    scrub_s_ = 0.0;
    rows_.clear();
    error_.clear();
    return {};
}

Expected<double> ReplayPanel::evaluate(const AppConfig& config) {
    if (!evaluator_) return makeError(ErrorCode::kUnsupported, "no prediction evaluator");
    const auto t0 = std::chrono::steady_clock::now();
    Expected<std::vector<ReplayEvalRow>> rows = evaluator_(config);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!rows) {
        error_ = rows.error().message;
        return rows.error();
    }
    rows_ = std::move(*rows);
    last_eval_s_ = s;
    error_.clear();
    return s;
}

std::size_t ReplayPanel::indexAt(double t_rel_s) const {
    if (t_s_.empty()) return 0;
    const double t = t_s_.front() + t_rel_s;
    const auto it = std::lower_bound(t_s_.begin(), t_s_.end(), t);
    return std::min<std::size_t>(static_cast<std::size_t>(it - t_s_.begin()), t_s_.size() - 1);
}

void ReplayPanel::setScrubS(double t_rel_s) { scrub_s_ = std::clamp(t_rel_s, 0.0, durationS()); }

Eigen::Quaterniond ReplayPanel::scrubOrientation() const {
    if (world_from_head_.empty()) return Eigen::Quaterniond::Identity();
    return world_from_head_[indexAt(scrub_s_)];
}

double ReplayPanel::scrubSpeedDegS() const {
    if (speed_deg_s_.empty()) return 0.0;
    const double frac = durationS() > 0.0 ? scrub_s_ / durationS() : 0.0;
    const auto i = std::min(speed_deg_s_.size() - 1, static_cast<std::size_t>(frac * double(speed_deg_s_.size())));
    return speed_deg_s_[i];
}

void ReplayPanel::draw(const AppConfig& config, bool config_changed) {
    if (!loaded()) {
        ImGui::TextUnformatted("no log loaded (riftlab demo --replay FILE)");
        return;
    }
    ImGui::Text("%s: %zu samples, %.1f s", log_.name.c_str(), log_.records.size(), durationS());
    float scrub = static_cast<float>(scrub_s_);
    if (ImGui::SliderFloat("time (s)##replay", &scrub, 0.0f, static_cast<float>(durationS()), "%.2f")) {
        setScrubS(scrub);
    }
    ImGui::PlotLines("##replay_speed", speed_deg_s_.data(), static_cast<int>(speed_deg_s_.size()), 0,
                     "angular speed over the log (deg/s)", 0.0f, FLT_MAX, ImVec2(-1, 40));
    if (config_changed || (rows_.empty() && error_.empty())) (void)evaluate(config);
    if (!error_.empty()) {
        ImGui::TextWrapped("evaluation failed: %s", error_.c_str());
        return;
    }
    ImGui::Text("whole-log evaluation: %.3f s", last_eval_s_);
    if (ImGui::BeginTable("replay_eval", 5, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg)) {
        ImGui::TableSetupColumn("predictor");
        ImGui::TableSetupColumn("horizon ms");
        ImGui::TableSetupColumn("mean deg");
        ImGui::TableSetupColumn("p99 deg");
        ImGui::TableSetupColumn("worst deg");
        ImGui::TableHeadersRow();
        for (const ReplayEvalRow& r : rows_) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(r.predictor.c_str());
            ImGui::TableNextColumn();
            ImGui::Text("%.0f", r.horizon_ms);
            ImGui::TableNextColumn();
            ImGui::Text("%.3f", r.mean_deg);
            ImGui::TableNextColumn();
            ImGui::Text("%.3f", r.p99_deg);
            ImGui::TableNextColumn();
            ImGui::Text("%.3f", r.worst_deg);
        }
        ImGui::EndTable();
    }
}

}  // namespace riftlab::app::ui
