#include "app/ui/tuning_ui.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "app/common/keys.hpp"
#include "app/ui/live_comparison.hpp"
#include "app/ui/plot_widget.hpp"
#include "app/ui/replay_panel.hpp"

namespace riftlab::app::ui {

namespace {

enum SeriesIndex {
    kSpeed,
    kError,
    kAge,
    kHorizon,
    kPacketRate,
    kLost,
    kDisplayCorrection,
    kFilterCorrection,
    kSeriesCount,
};

// Short label: the key without its section.
std::string shortName(const ParamDescriptor& d) {
    const std::size_t dot = d.key.rfind('.');
    return dot == std::string::npos ? d.key : d.key.substr(dot + 1);
}

void tooltip(const ParamDescriptor& d, const AppConfig& defaults) {
    if (!ImGui::IsItemHovered()) return;
    ImGui::BeginTooltip();
    ImGui::TextUnformatted(d.key.c_str());
    ImGui::TextUnformatted(d.description.c_str());
    const std::string extra =
        "default " + formatValue(d.get(defaults)) + (d.unit.empty() ? "" : " " + d.unit) + "; " + rangeText(d);
    ImGui::TextUnformatted(extra.c_str());
    ImGui::EndTooltip();
}

}  // namespace

bool drawParamWidget(const ParamDescriptor& d, AppConfig& config, std::string* error) {
    static const AppConfig defaults;
    const std::string label = shortName(d) + (d.unit.empty() ? "" : " (" + d.unit + ")") + "##" + d.key;
    const ParamValue current = d.get(config);
    std::optional<ParamValue> next;
    switch (d.type) {
        case ParamType::kBool: {
            bool b = std::get<bool>(current);
            if (ImGui::Checkbox(label.c_str(), &b)) next = b;
            break;
        }
        case ParamType::kInt: {
            auto v = static_cast<int>(std::get<std::int64_t>(current));
            const int lo = static_cast<int>(std::max(d.min, -1e9)), hi = static_cast<int>(std::min(d.max, 1e9));
            const bool slider = hi - lo <= 1000;
            const bool changed =
                slider ? ImGui::SliderInt(label.c_str(), &v, lo, hi) : ImGui::InputInt(label.c_str(), &v);
            if (changed) next = static_cast<std::int64_t>(v);
            break;
        }
        case ParamType::kDouble: {
            double v = std::get<double>(current);
            // Logarithmic for ranges over decades that start above zero (windows, speeds, rates).
            const bool log_scale = d.min > 0.0 && d.max / d.min >= 100.0;
            ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp;
            if (log_scale) flags |= ImGuiSliderFlags_Logarithmic;
            const char* fmt = std::abs(d.max) <= 1.0 ? "%.4f" : (d.max <= 20.0 ? "%.3f" : "%.1f");
            if (ImGui::SliderScalar(label.c_str(), ImGuiDataType_Double, &v, &d.min, &d.max, fmt, flags)) next = v;
            break;
        }
        case ParamType::kChoice: {
            const std::string cur = std::get<std::string>(current);
            if (ImGui::BeginCombo(label.c_str(), cur.c_str())) {
                for (const std::string& c : d.choices) {
                    if (ImGui::Selectable(c.c_str(), c == cur) && c != cur) next = c;
                }
                ImGui::EndCombo();
            }
            break;
        }
        case ParamType::kString: {
            char buf[256];
            std::snprintf(buf, sizeof buf, "%s", std::get<std::string>(current).c_str());
            if (ImGui::InputText(label.c_str(), buf, sizeof buf, ImGuiInputTextFlags_EnterReturnsTrue)) {
                next = std::string(buf);
            }
            break;
        }
        case ParamType::kDoubleArray: {
            // Read-only summary: arrays are fitted (calibration), not tuned by hand.
            const std::string text = shortName(d) + " = " + formatValue(current);
            ImGui::TextUnformatted(text.c_str());
            break;
        }
    }
    tooltip(d, defaults);
    if (!next) return false;
    Expected<ParamValue> valid = validateValue(d, *next);
    AppConfig updated = config;
    if (valid) d.set(updated, *valid);
    // The checks across keys too (an SG order below its window), as for the config file and --set.
    Expected<void> whole = valid ? validateConfig(updated) : Expected<void>(valid.error());
    if (!whole) {
        if (error) *error = whole.error().message;
        return false;
    }
    config = std::move(updated);
    return true;
}

const std::vector<UiSection>& uiSections() {
    static const std::vector<UiSection> sections = [] {
        std::vector<UiSection> out(paramGroups().size());
        for (std::size_t i = 0; i < out.size(); ++i) out[i].group = &paramGroups()[i];
        for (const ParamDescriptor& d : paramDescriptors()) {
            if (d.group >= out.size()) continue;  // a row without a panel: test_config_fields fails on it
            (d.advanced ? out[d.group].advanced : out[d.group].rows).push_back(&d);
        }
        return out;
    }();
    return sections;
}

void resetToDefaults(AppConfig& config) {
    static const AppConfig defaults;
    for (const UiSection& s : uiSections()) {
        if (s.group->wizard) continue;
        for (const auto* rows : {&s.rows, &s.advanced}) {
            for (const ParamDescriptor* d : *rows) d->set(config, d->get(defaults));
        }
    }
}

TuningUi::TuningUi(const AppConfig& config, std::string config_path)
    : config_(config), config_path_(std::move(config_path)) {
    const double w = config_.app.plot_window_s;
    series_ = {
        PlotSeries("angular speed", "deg/s", w),
        PlotSeries("prediction error (predicted vs observed)", "deg", w),
        PlotSeries("newest sample age", "ms", w),
        PlotSeries("prediction horizon", "ms", w),
        PlotSeries("packet rate", "Hz", w),
        PlotSeries("lost samples (total)", "samples", w),
        PlotSeries("display correction (red: its bound then)", "deg/s", w),
        PlotSeries("filter correction (tilt + yaw, not shown)", "deg/s", w),
    };
}

TuningUi::~TuningUi() = default;

void TuningUi::setReplayPanel(ReplayPanel* panel) {
    replay_ = panel;
    if (replay_ != nullptr) replay_->setToasts(&toasts_);
}

void TuningUi::notify(const std::string& text) {
    status_.message = message_shown_ = text;
    toasts_.info(text, ImGui::GetCurrentContext() ? ImGui::GetTime() : 0.0);
}

void TuningUi::notifyError(const std::string& text) {
    status_.message = message_shown_ = text;
    toasts_.error(text, ImGui::GetCurrentContext() ? ImGui::GetTime() : 0.0);
}

void TuningUi::addLive(const LiveSample& s) {
    const double values[kSeriesCount] = {
        s.angular_speed_deg_s, s.prediction_error_deg,     s.sample_age_ms,          s.horizon_ms, s.packet_rate_hz,
        s.lost_samples,        s.display_correction_deg_s, s.filter_correction_deg_s};
    for (int i = 0; i < kSeriesCount; ++i) {
        // The display correction keeps its bound per sample (drawn as it was then, not today's across the history).
        const double ref = i == kDisplayCorrection ? s.display_bound_deg_s : std::numeric_limits<double>::quiet_NaN();
        if (std::isfinite(values[i])) series_[static_cast<std::size_t>(i)].add(s.t_s, values[i], ref);
    }
}

bool TuningUi::drawSection(const UiSection& section) {
    const char* title = section.group->title.c_str();
    bool changed = false;
    if (!ImGui::CollapsingHeader(title, section.group->open_by_default ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
        return false;
    }
    ImGui::PushID(title);
    const auto widgets = [&](const std::vector<const ParamDescriptor*>& rows) {
        for (const ParamDescriptor* d : rows) {
            std::string error;
            changed = drawParamWidget(*d, config_, &error) || changed;
            if (!error.empty()) notifyError("not applied: " + error);
        }
    };
    widgets(section.rows);
    if (!section.advanced.empty() && ImGui::TreeNode("Advanced")) {
        widgets(section.advanced);
        ImGui::TreePop();
    }
    ImGui::PopID();
    return changed;
}

void TuningUi::drawWizard(const UiSection& section, UiActions& actions) {
    if (!ImGui::CollapsingHeader(section.group->title.c_str())) return;
    const auto& cal = config_.mag_calibration;
    ImGui::Text("stored: %s, residual %.4f gauss", cal.valid ? "yes" : "none", cal.residual);
    switch (wizard_.phase()) {
        case MagWizard::Phase::kIdle:
            ImGui::TextWrapped("Start, then turn the head through every direction (look up, down, all around, tilt).");
            if (ImGui::Button("Start collecting")) wizard_.start();
            break;
        case MagWizard::Phase::kCollecting: {
            const float cov = static_cast<float>(wizard_.coverage());
            char overlay[64];
            std::snprintf(overlay, sizeof overlay, "coverage %.0f%% (need %.0f%%)", 100.0 * cov,
                          100.0 * wizard_.minCoverage());
            ImGui::ProgressBar(cov, ImVec2(-1, 0), overlay);
            ImGui::Text("%zu samples (%ld rejected)", wizard_.samples(), wizard_.rejected());
            if (ImGui::Button("Fit")) {
                if (auto why = wizard_.fit()) notifyError("calibration: " + *why);
            }
            ImGui::SameLine();
            if (ImGui::Button("Discard")) wizard_.discard();
            break;
        }
        case MagWizard::Phase::kFitted: {
            const MagFitResult& r = *wizard_.result();
            ImGui::Text("offset %.3f %.3f %.3f gauss", r.offset.x(), r.offset.y(), r.offset.z());
            ImGui::Text("field %.3f gauss, residual %.4f gauss (%.1f%%)", r.field_norm, r.residual,
                        100.0 * r.relative_residual);
            if (ImGui::Button("Accept")) {
                AppConfig updated = config_;
                wizard_.accept(updated);
                if (Expected<void> ok = validateConfig(updated); ok) {  // as every other edit (drawParamWidget)
                    config_ = std::move(updated);
                    actions.config_changed = true;
                    notify("calibration accepted (Save to keep it)");
                } else {
                    notifyError("calibration not applied: " + ok.error().message);
                }
            }
            ImGui::SameLine();
            if (ImGui::Button("Discard")) wizard_.discard();
            break;
        }
    }
}

void TuningUi::drawPlots(float x, float y, float w, float h) {
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.85f);
    if (ImGui::Begin("Live plots")) {
        char window_label[64];
        std::snprintf(window_label, sizeof window_label, "last %.0f s (dashed: mean)", config_.app.plot_window_s);
        ImGui::TextUnformatted(window_label);
        const float line_h = ImGui::GetTextLineHeightWithSpacing();
        // The prediction error (every predictor, log axis) gets two slots of the height, the others one each.
        const float slot_h = (h - 60.0f - static_cast<float>(series_.size()) * (8.0f + line_h) - 2.0f * line_h) /
                             static_cast<float>(series_.size() + 1);
        const float plot_h = std::max(28.0f, slot_h);
        for (std::size_t i = 0; i < series_.size(); ++i) {
            PlotSeries& s = series_[i];
            s.setWindowS(config_.app.plot_window_s);
            const SeriesStats st = s.stats();
            PlotAxis axis;
            axis.unit = s.unit();
            char title[160];
            std::snprintf(title, sizeof title, "%s: %s", s.label().c_str(), formatTick(st.last, s.unit()).c_str());
            if (s.size() == 0) std::snprintf(title, sizeof title, "%s: no data", s.label().c_str());
            axis.log_scale = i == kError;  // the predictors' errors span decades: each readable on a log axis
            axis.time_labels = i + 1 == series_.size();
            std::vector<PlotLine> lines;
            if (i == kError && comparison_ != nullptr) {
                comparison_->setPlotWindowS(config_.app.plot_window_s);
                std::snprintf(title, sizeof title, "prediction error (deg, log), thick: shown");
                static const ImU32 kColors[] = {IM_COL32(160, 160, 160, 255), IM_COL32(90, 170, 250, 255),
                                                IM_COL32(250, 170, 60, 255), IM_COL32(110, 220, 110, 255)};
                const auto& cs = comparison_->predictors();
                for (std::size_t j = 0; j < cs.size(); ++j) {
                    const bool sel = j == comparison_->selected();
                    lines.push_back({&cs[j].errors, kColors[j % 4], cs[j].name + (sel ? " (shown)" : ""),
                                     cs[j].scored > 0 ? cs[j].meanDeg() : std::numeric_limits<double>::quiet_NaN(),
                                     sel ? 2.5f : 1.0f});
                }
            } else {
                lines.push_back({&s, IM_COL32(230, 230, 230, 255), "", s.size() ? st.mean : std::nan(""), 1.0f});
            }
            axis.title = title;
            drawPlot(s.label().c_str(), lines, axis, i == kError ? 2.0f * plot_h : plot_h);
        }
    }
    ImGui::End();
}

UiActions TuningUi::draw(float display_w_px, float display_h_px) {
    UiActions actions;
    const float panel_w = std::min(380.0f, display_w_px * 0.34f);
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(panel_w, display_h_px - 16), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.88f);
    if (ImGui::Begin("riftlab tuning")) {
        ImGui::PushItemWidth(ImGui::GetWindowWidth() * 0.42f);
        ImGui::TextWrapped("%s", status_.source.c_str());
        ImGui::Text("frame %ld, %.1f fps", status_.frame, status_.fps);
        ImGui::SameLine();
        ImGui::Checkbox("HUD in the headset", &hud_visible_);
        ImGui::TextWrapped("%s", keysLine().c_str());  // app/common/keys.hpp: the keys the windows act on
        ImGui::Checkbox("keys on the HUD", &hud_keys_visible_);
        if (std::isfinite(status_.age_max_ms)) {
            ImGui::Text("sample age p50 %.2f / p99 %.2f / max %.2f ms", status_.age_p50_ms, status_.age_p99_ms,
                        status_.age_max_ms);
        }
        if (ImGui::Button("Recenter (R)")) actions.recenter = true;
        ImGui::SameLine();
        if (ImGui::Button("Save config")) actions.save_config = true;
        ImGui::SameLine();
        if (ImGui::Button("Defaults")) {
            resetToDefaults(config_);
            actions.config_changed = true;
        }
        bool changed = false;
        for (const UiSection& section : uiSections()) {
            if (section.group->wizard) {
                drawWizard(section, actions);
            } else {
                changed = drawSection(section) || changed;
            }
        }
        actions.config_changed = actions.config_changed || changed;
        if (!status_.message.empty()) ImGui::TextWrapped("last: %s", status_.message.c_str());
        ImGui::PopItemWidth();
    }
    ImGui::End();
    const float plots_w = std::min(460.0f, display_w_px * 0.38f);
    drawPlots(display_w_px - plots_w - 8, 8, plots_w, std::min(display_h_px - 16, 640.0f));
    if (replay_ != nullptr) {  // the top of the display, between the panel and the plots
        const float x = panel_w + 16.0f, w = std::max(300.0f, display_w_px - panel_w - plots_w - 40.0f);
        replay_->drawWindow(config_, actions.config_changed, x, 8.0f, w);
    }
    if (status_.message != message_shown_) {  // set by the loop through status().message
        toasts_.info(status_.message, ImGui::GetTime());
        message_shown_ = status_.message;
    }
    toasts_.draw(ImGui::GetTime(), display_w_px);
    return actions;
}

}  // namespace riftlab::app::ui
