// The tuning overlay (Dear ImGui): panels generated from the config's descriptor table (its paramGroups(): predictor,
// filter, neck and torso, display, app; the advanced rows folded under "Advanced"), "Defaults" from it, recenter, the
// magnetometer calibration wizard, live scrolling plots and the replay mode. It edits a copy of the config and reports
// changes; the demo hands them to the tracker and renderer through their setParams(). Knows nothing of windows or GL:
// call draw() between ImGui::NewFrame() and ImGui::Render().
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "app/config/config.hpp"
#include "app/ui/mag_wizard.hpp"
#include "app/ui/plot_series.hpp"
#include "app/ui/toasts.hpp"

namespace riftlab::app::ui {

class ReplayPanel;
class LiveComparison;
struct UiSection;

// One frame's telemetry, fed by the demo loop. NaN where a value is not known (it is then not plotted).
struct LiveSample {
    double t_s = 0.0;                                                        // s, tracker time of the frame
    double angular_speed_deg_s = std::numeric_limits<double>::quiet_NaN();   // deg/s, |omega| of the newest sample
    double prediction_error_deg = std::numeric_limits<double>::quiet_NaN();  // deg, predicted vs later observed
    double sample_age_ms = std::numeric_limits<double>::quiet_NaN();         // ms, newest sample's age at render
    double horizon_ms = std::numeric_limits<double>::quiet_NaN();            // ms, prediction interval used
    double packet_rate_hz = std::numeric_limits<double>::quiet_NaN();        // Hz, reports per second
    double lost_samples = std::numeric_limits<double>::quiet_NaN();          // count since start
    // deg/s, rotation applied to the shown orientation beyond the gyro integration since the last frame, and its bound
    double display_correction_deg_s = std::numeric_limits<double>::quiet_NaN();
    double display_bound_deg_s = std::numeric_limits<double>::quiet_NaN();
    // deg/s, the filter's own tilt + yaw corrections since the last frame (kept off the display by the bound)
    double filter_correction_deg_s = std::numeric_limits<double>::quiet_NaN();
};

// What the user asked for in this frame.
struct UiActions {
    bool config_changed = false;  // some parameter changed: apply config() live
    bool recenter = false;        // set the current heading as forward
    bool save_config = false;     // write config() to configPath()
    bool quit = false;
};

struct UiStatus {
    std::string source;  // first line of the source ("source: ...")
    double fps = 0.0;    // frames per second of the loop
    long frame = 0;
    // ms, the newest-sample age over the run so far (shown when finite)
    double age_p50_ms = std::numeric_limits<double>::quiet_NaN();
    double age_p99_ms = std::numeric_limits<double>::quiet_NaN();
    double age_max_ms = std::numeric_limits<double>::quiet_NaN();
    // Last result (saved, errors): a new text here is also shown as an info toast at the next draw(); prefer
    // TuningUi::notify / notifyError, which also say whether it is an error.
    std::string message;
};

class TuningUi {
public:
    TuningUi(const AppConfig& config, std::string config_path);
    ~TuningUi();

    const AppConfig& config() const { return config_; }
    void setConfig(const AppConfig& config) { config_ = config; }
    const std::string& configPath() const { return config_path_; }

    void addLive(const LiveSample& s);
    // Raw magnetometer samples for the calibration wizard (only used while it is collecting).
    void addMagSample(const Eigen::Vector3d& mag_imu) { wizard_.addSample(mag_imu); }
    MagWizard& wizard() { return wizard_; }
    UiStatus& status() { return status_; }
    // Toasts near the top of the window (drawn by draw(); on ImGui's clock, ImGui::GetTime()). notify* also set
    // status().message. Call them with an ImGui context alive.
    Toasts& toasts() { return toasts_; }
    void notify(const std::string& text);
    void notifyError(const std::string& text);

    // Replay mode: a panel with its own log and evaluation (optional; nullptr hides it), drawn as its own window
    // "Replay" at the top between the settings panel and the plots; its toasts go to toasts().
    void setReplayPanel(ReplayPanel* panel);
    // Whether the HUD is drawn in the headset (checkbox "HUD in the headset"): starts at app.hud_visible (the session
    // sets it); H and the checkbox flip it.
    bool hudVisible() const { return hud_visible_; }
    void setHudVisible(bool visible) { hud_visible_ = visible; }
    // Whether the HUD lists the keys (checkbox "keys on the HUD" under the panel's Keys line; HudFigures::show_keys).
    bool hudKeysVisible() const { return hud_keys_visible_; }
    void setHudKeysVisible(bool visible) { hud_keys_visible_ = visible; }

    // Live comparison (optional): the prediction-error plot then shows every predictor with its mean.
    void setComparison(LiveComparison* comparison) { comparison_ = comparison; }

    // Builds the ImGui windows for a display of the given size (px). Returns what the user did.
    UiActions draw(float display_w_px, float display_h_px);

    // The plots, for tests and for the headless CSV.
    const std::vector<PlotSeries>& series() const { return series_; }

private:
    bool drawSection(const UiSection& section);
    void drawPlots(float x, float y, float w, float h);
    void drawWizard(const UiSection& section, UiActions& actions);

    AppConfig config_;
    std::string config_path_;
    std::vector<PlotSeries> series_;
    MagWizard wizard_;
    UiStatus status_;
    std::string message_shown_;  // status_.message already pushed as a toast
    Toasts toasts_;
    ReplayPanel* replay_ = nullptr;
    LiveComparison* comparison_ = nullptr;
    bool hud_visible_ = true;
    bool hud_keys_visible_ = false;
};

// The settings window's panels, from the parameter table: paramGroups() in their order, each with its rows in the
// table's order, the advanced ones apart (folded under the panel's "Advanced" node). Every row is in exactly one.
struct UiSection {
    const ParamGroup* group = nullptr;
    std::vector<const ParamDescriptor*> rows;      // drawn open (a wizard's: shown by the wizard)
    std::vector<const ParamDescriptor*> advanced;  // under "Advanced"
};
const std::vector<UiSection>& uiSections();

// The "Defaults" button: every parameter of a panel with widgets back to its default (the stored magnetometer fit,
// the wizard's panel, is kept).
void resetToDefaults(AppConfig& config);

// One widget for one parameter, from its descriptor (checkbox, slider with the range and unit, combo for names,
// input for text and arrays). Returns true when the value changed; the new config has passed validateValue and
// validateConfig (the checks across keys). A value refused by either leaves the config as it was and, when `error`
// is given, says why there.
bool drawParamWidget(const ParamDescriptor& d, AppConfig& config, std::string* error = nullptr);

}  // namespace riftlab::app::ui
