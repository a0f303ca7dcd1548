#include "app/ui/replay_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>

#include "app/eval/parallel_eval.hpp"
#include "app/ui/toasts.hpp"
#include "tracker/log/log_reader.hpp"
#include "tracker/units.hpp"

namespace riftlab::app::ui {

Expected<void> ReplayPanel::load(const std::string& path, const AppConfig& config) {
    Expected<tracker::log::ImuLog> log = tracker::log::readImuLog(path);
    if (!log) return log.error();
    if (log->records.empty()) return makeError(ErrorCode::kParse, path + ": the log holds no samples");
    log_ = std::move(*log);
    path_ = path;
    std::vector<tracker::ImuSample> samples;
    std::vector<bool> movement;
    samples.reserve(log_.records.size());
    movement.reserve(log_.records.size());
    for (const auto& r : log_.records) {
        samples.push_back(r.sample);
        movement.push_back(r.movement);
    }
    track_ = std::make_shared<tracker::eval::OrientationTrack>(
        tracker::eval::runFilter(log_.name, samples, config.fusion, movement));
    t_s_.clear();
    speed_deg_s_.clear();
    const auto& ts = track_->samples;
    if (ts.empty()) return makeError(ErrorCode::kParse, path + ": the filter accepted no samples of the log");
    const std::size_t decimate = std::max<std::size_t>(1, ts.size() / 2000);
    t_s_.reserve(ts.size());
    for (std::size_t i = 0; i < ts.size(); ++i) {
        t_s_.push_back(ts[i].t_s);
        if (i % decimate == 0) speed_deg_s_.push_back(static_cast<float>(ts[i].omega_head.norm() * kRadToDeg));
    }
    scrub_s_ = 0.0;
    rows_.clear();
    error_.clear();
    return {};
}

ReplayEvaluator makeReplayEvaluator(std::shared_ptr<const tracker::eval::OrientationTrack> track) {
    return [track](const AppConfig& config) -> Expected<std::vector<ReplayEvalRow>> {
        if (!track) return makeError(ErrorCode::kInvalidArgument, "no log loaded");
        std::vector<tracker::eval::PredictorConfig> predictors;
        for (auto kind : {tracker::PredictorKind::kNone, tracker::PredictorKind::kConstantVelocity,
                          tracker::PredictorKind::kConstantAcceleration, tracker::PredictorKind::kAdaptive}) {
            tracker::eval::PredictorConfig p;
            p.name = tracker::predictorName(kind);
            p.params = config.prediction;
            p.params.kind = kind;
            predictors.push_back(p);
        }
        tracker::eval::PredictionEvalParams params;
        params.horizons_s = {config.horizon.fixed_ms * 1e-3};
        // evaluatePrediction is pure: the predictors run on every core, as `riftlab eval prediction` does.
        const auto results = evaluatePredictionParallel({track.get()}, predictors, params);
        std::vector<ReplayEvalRow> rows;
        for (const auto& r : results)
            rows.push_back({r.predictor, r.horizon_s * 1e3, r.mean_deg, r.p99_deg, r.worst_deg});
        return rows;
    };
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
    if (!track_ || track_->samples.empty()) return Eigen::Quaterniond::Identity();
    return track_->samples[indexAt(scrub_s_)].world_from_head;
}

double ReplayPanel::scrubSpeedDegS() const {
    if (speed_deg_s_.empty()) return 0.0;
    const double frac = durationS() > 0.0 ? scrub_s_ / durationS() : 0.0;
    const auto i = std::min(speed_deg_s_.size() - 1, static_cast<std::size_t>(frac * double(speed_deg_s_.size())));
    return speed_deg_s_[i];
}

void ReplayPanel::drawTransport() {
    ReplayTransport& t = *transport_;
    if (ImGui::Button(t.playing() ? "Pause" : "Play", ImVec2(64, 0))) t.setPlaying(!t.playing());
    ImGui::SameLine();
    if (ImGui::Button("Step")) t.stepFrame();
    ImGui::SameLine();
    bool loop = t.looping();
    if (ImGui::Checkbox("Loop", &loop)) t.setLooping(loop);
    ImGui::SameLine();
    float speed = static_cast<float>(t.speed());
    ImGui::SetNextItemWidth(std::max(60.0f, ImGui::GetContentRegionAvail().x));
    if (ImGui::SliderFloat("##replay_speed_x", &speed, static_cast<float>(ReplayTransport::kMinSpeed),
                           static_cast<float>(ReplayTransport::kMaxSpeed), "speed %.2fx",
                           ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp)) {
        t.setSpeed(speed);
    }
    // The time slider follows playback; dragging shows the new time and seeks when let go.
    float pos = dragging_ ? drag_s_ : static_cast<float>(t.positionS());
    char fmt[64];
    std::snprintf(fmt, sizeof fmt, "%%.2f / %.2f s", t.durationS());
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x);
    ImGui::SliderFloat("##replay_time", &pos, 0.0f, static_cast<float>(t.durationS()), fmt);
    if (ImGui::IsItemActive()) {
        dragging_ = true;
        drag_s_ = pos;
    }
    if (ImGui::IsItemDeactivated() && dragging_) {
        t.seek(drag_s_);
        dragging_ = false;
    }
    if (t.atEnd()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.75f, 0.3f, 1.0f));
        ImGui::TextWrapped("END OF LOG (%.2f s): the view holds the last sample; Play starts again, or tick Loop.",
                           t.durationS());
        ImGui::PopStyleColor();
        if (!end_shown_ && toasts_ != nullptr) toasts_->info("replay: end of log " + log_.name, ImGui::GetTime());
        end_shown_ = true;
    } else {
        end_shown_ = false;
    }
}

void ReplayPanel::drawTable() {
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

void ReplayPanel::draw(const AppConfig& config, bool config_changed) {
    if (!loaded()) {
        ImGui::TextUnformatted("no log loaded (riftlab demo --replay FILE)");
        return;
    }
    ImGui::Text("%s: %zu samples, %.1f s", log_.name.c_str(), log_.records.size(), durationS());
    if (transport_ != nullptr) {
        drawTransport();
    } else {
        float scrub = static_cast<float>(scrub_s_);
        if (ImGui::SliderFloat("time (s)##replay", &scrub, 0.0f, static_cast<float>(durationS()), "%.2f")) {
            setScrubS(scrub);
        }
    }
    ImGui::PlotLines("##replay_speed", speed_deg_s_.data(), static_cast<int>(speed_deg_s_.size()), 0,
                     "angular speed over the log (deg/s)", 0.0f, FLT_MAX, ImVec2(ImGui::GetContentRegionAvail().x, 40));
    if (transport_ != nullptr && durationS() > 0.0) {  // where playback is, on the speed plot
        const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
        const float x = a.x + (b.x - a.x) * static_cast<float>(transport_->positionS() / durationS());
        ImGui::GetWindowDrawList()->AddLine(ImVec2(x, a.y), ImVec2(x, b.y), IM_COL32(255, 210, 80, 255), 2.0f);
    }
    if (config_changed || (rows_.empty() && error_.empty())) {
        if (auto ok = evaluate(config); !ok && toasts_ != nullptr) {
            toasts_->error("replay evaluation: " + ok.error().message, ImGui::GetTime());
        }
    }
    drawTable();
}

void ReplayPanel::drawWindow(const AppConfig& config, bool config_changed, float x, float y, float w) {
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(w, 0.0f), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.88f);
    if (ImGui::Begin("Replay")) draw(config, config_changed);
    ImGui::End();
}

}  // namespace riftlab::app::ui
