// The application's configuration: one AppConfig aggregate of the tracker, predictor, neck/torso, renderer and app
// parameters, a single descriptor table (key = the field's path, type, unit, default, range, one-line description,
// the UI panel, advanced or not) that the config file, --set, the tuning UI (its panels and "Defaults"),
// `riftlab demo --print-config` and docs/app.md's table all follow, and JSON load/save with validation. The parts:
// app/config/config_table.cpp (the table), config_validate.cpp (ranges, checks across fields, suggestions),
// config_codec.cpp (JSON, --set text, the file) and config_printer.cpp (the table as text or Markdown).
// Units: as in each params struct (SI; other units in the key names, e.g. `_ms`, `_deg`).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "base/expected.hpp"
#include "render/frame_timing.hpp"
#include "render/stereo_math.hpp"
#include "tracker/body/neck_model.hpp"
#include "tracker/body/torso_model.hpp"
#include "tracker/fusion/display_orientation.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/predict/predictor.hpp"
#include "tracker/tracker.hpp"

namespace riftlab::app {

// Settings of the application itself (not of the tracker or the renderer).
struct AppSettings {
    bool ui_visible = true;                    // show the tuning overlay at start (toggle with F1 in a window)
    bool hud_visible = true;                   // show the in-headset HUD at start (toggle with H or the UI's checkbox)
    int headless_frames = 120;                 // frames a headless demo renders when --frames is not given
    double frame_rate_hz = 60.0;               // Hz, frame rate of a headless run (the DK1 panel runs at 60 Hz)
    int window_width_px = 1280;                // px, desktop window width (the DK1 panel is 1280x800)
    int window_height_px = 800;                // px, desktop window height
    bool fullscreen_on_rift = true;            // go full screen on a 1280x800 monitor when one is found
    double plot_window_s = 5.0;                // s, time span of the scrolling plots
    std::string sim_scenario = "look_around";  // scenario of the simulated head used by --source auto
};

// How far ahead the demo predicts (the horizon handed to the predictor each frame).
enum class HorizonMode {
    kPhotons,  // to the time each eye's photons are seen (frame-timing model), the paper's latency interval
    kFixed,    // a fixed interval after the newest sample (the paper's 20 / 40 ms experiments)
};
struct HorizonSettings {
    HorizonMode mode = HorizonMode::kPhotons;
    double fixed_ms = 40.0;  // ms, the horizon in kFixed mode
};

// Magnetometer calibration saved by `riftlab calibrate`: corrected = matrix * (raw - offset). Identity when unset.
// Settings of the tracker facade itself (tracker::TrackerParams besides its parts' params).
struct TrackerSettings {
    int history_capacity = tracker::TrackerParams{}.history_capacity;  // poses kept for "orientation at t" queries
};

struct MagCalibrationConfig {
    bool valid = false;                                        // true once a fit has been accepted
    std::vector<double> offset = {0.0, 0.0, 0.0};              // hard-iron offset, in the magnetometer's unit
    std::vector<double> matrix = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // soft-iron correction, row-major 3x3, unitless
    double residual = 0.0;                                     // RMS fit residual, in the magnetometer's unit
};

struct AppConfig {
    AppSettings app;
    HorizonSettings horizon;
    tracker::FusionParams fusion;
    tracker::DisplayParams display;  // corrections of the shown orientation (tracker/fusion/display_orientation)
    tracker::PredictionParams prediction;
    TrackerSettings tracker;  // the rest of tracker::TrackerParams (trackerParams() assembles them)
    tracker::NeckModelParams neck;
    tracker::TorsoParams torso;
    render::StereoParams stereo;  // the IPD is neck.ipd_m (one setting for the eyes and the renderer)
    render::FrameTimingParams timing;
    MagCalibrationConfig mag_calibration;
};

// One value of a parameter, as read from or written to the file and the UI.
using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

enum class ParamType {
    kBool,
    kInt,
    kDouble,
    kChoice,       // a string out of `choices` (enums are stored by name)
    kString,       // free text
    kDoubleArray,  // `size` numbers, each within [min, max]
};

// The tuning UI's panels, in the order it draws them; every row of the table is in one (ParamDescriptor::group).
struct ParamGroup {
    std::string title;             // the panel's header, e.g. "Filter"
    bool open_by_default = false;  // the header starts open
    bool wizard = false;  // drawn by the magnetometer calibration wizard (fitted values, not widgets; not reset by
                          // the UI's "Defaults")
};
const std::vector<ParamGroup>& paramGroups();

struct ParamDescriptor {
    // The AppConfig member get and set use, as written in C++ ("prediction.kind",
    // "fusion.mag_four_point.min_angle_rad"): the key of the file ("section": {"rest": ...}, the section being the text
    // before the first '.'), of --set, the UI and the table.
    std::string key;
    ParamType type = ParamType::kDouble;
    std::string unit;  // "" when unitless; shown with the value
    double min = 0.0;  // inclusive range for kInt, kDouble and each kDoubleArray element
    double max = 0.0;
    std::vector<std::string> choices;  // kChoice only
    std::size_t size = 0;              // kDoubleArray only
    std::string description;           // one line for the table, the docs and the UI tooltip
    std::function<ParamValue(const AppConfig&)> get;
    std::function<void(AppConfig&, const ParamValue&)> set;  // the value has been validated already
    std::size_t group = 0;                                   // index in paramGroups(): the UI panel that shows it
    bool advanced = false;  // one a first-time user should leave alone: folded under the panel's "Advanced" node
};

// The table: every parameter exactly once. The default of a parameter is get(AppConfig{}).
// The tracker's parameters from a config (the stored magnetometer fit applied to the filter's calibration): what the
// demo and `eval stability` run with.
tracker::TrackerParams trackerParams(const AppConfig& config);

const std::vector<ParamDescriptor>& paramDescriptors();
const ParamDescriptor* findParam(std::string_view key);

// Keys renamed when the keys became the field paths: old key -> key. The config file and --set still take an old key
// (with a note on stderr naming the new one); --save-config writes the new ones.
struct RenamedKey {
    std::string old_key;
    std::string key;
};
const std::vector<RenamedKey>& renamedKeys();
// The key for `key`: the new key for a renamed one, else `key` itself.
std::string currentKey(std::string_view key);
// Where the deprecation notes go (default: a line on stderr); a test may catch them. Returns the previous one.
using ConfigNoteSink = std::function<void(const std::string&)>;
ConfigNoteSink setConfigNoteSink(ConfigNoteSink sink);

// The AppConfig fields deliberately without a row, each with the reason (values the device or another row sets).
// Every other field of the params structs (and of tracker::TrackerParams, which trackerParams() assembles) has a row:
// tests/app/config/test_config_fields.cpp checks it field by field.
struct ConfigFieldExclusion {
    std::string_view field;  // the member's path, as a ParamDescriptor::key, e.g. "stereo.optics"
    std::string_view reason;
};
const std::vector<ConfigFieldExclusion>& configFieldExclusions();

// Checks a value against a descriptor; on success returns it normalised (an integer given for a double becomes a
// double). Errors name the key, the bad value and the allowed range or choices.
Expected<ParamValue> validateValue(const ParamDescriptor& d, const ParamValue& v);

// Sets one parameter from text (`--set key=value`): numbers, true/false, names or comma-separated arrays. Checks the
// value's range only: a caller runs validateConfig after the last one (applySettings does both).
Expected<void> setFromText(AppConfig& config, std::string_view assignment);

std::string formatValue(const ParamValue& v);
std::string rangeText(const ParamDescriptor& d);  // "0 to 1", "one of: a, b", "true or false"

// Default location: $XDG_CONFIG_HOME/riftlab/config.json, else $HOME/.config/riftlab/config.json, else the home
// folder of the password database (never the current folder).
std::string defaultConfigPath();

// Parses a JSON document (text) into a config over the defaults. Missing keys keep their defaults; unknown keys,
// wrong types and out-of-range values are errors, all reported at once, each on its own line, prefixed with
// `origin` (normally the file name). JSON syntax errors give line and column.
Expected<AppConfig> parseConfig(std::string_view json_text, std::string_view origin = "config");
std::string serializeConfig(const AppConfig& config);  // pretty JSON with every key, stable order

// The checks a config must pass wherever it comes from (file, --set, the UI, before --save-config, calibrate): every
// value in its range, then the checks across fields (an SG order below its window). kInvalidArgument naming the key.
Expected<void> validateConfig(const AppConfig& config);
// Applies `--set KEY=VALUE` assignments, then validateConfig; on an error the config is left unchanged.
Expected<void> applySettings(AppConfig& config, const std::vector<std::string>& assignments);

// Config files larger than this are refused (a real one is about 6 kB).
inline constexpr std::uintmax_t kMaxConfigBytes = 1 << 20;

// Loads `path` (a regular file of at most kMaxConfigBytes). A missing file gives the defaults when `missing_ok` (the
// default path), an error otherwise.
Expected<AppConfig> loadConfig(const std::string& path, bool missing_ok);
// Writes atomically (app/common/atomic_file.hpp), creating the folder when needed; refuses a config validateConfig
// rejects.
Expected<void> saveConfig(const std::string& path, const AppConfig& config);

// The parameter table as text (aligned columns) or as a Markdown table (docs/app.md), with current values.
std::string formatConfigTable(const AppConfig& config, bool markdown);

}  // namespace riftlab::app
