// The descriptor table: every parameter of AppConfig once, with its key, type, unit, range and one-line description,
// in the order of the file, the UI and --print-config; and the AppConfig fields deliberately left out of it.
#include <cmath>
#include <limits>

#include "app/config/config.hpp"

namespace riftlab::app {

namespace {

// Descriptor builders. Each entry names the field once: its text is the key (the member's path in AppConfig), and get
// and set are generated from the same expression, so a parameter is never listed twice and its key is its field.
#define RIFTLAB_BOOL(FIELD, DESC)                                                                                   \
    ParamDescriptor {                                                                                               \
#FIELD, ParamType::kBool, "", 0, 1,                                                                         \
            {}, 0, DESC,                                                                                            \
             [](const AppConfig& c)                                                                                 \
                  -> ParamValue { return bool(c.FIELD); }, [](AppConfig & c,                                        \
                                                              const ParamValue& v) { c.FIELD = std::get<bool>(v); } \
    }
#define RIFTLAB_INT(FIELD, UNIT, LO, HI, DESC)                                             \
    ParamDescriptor {                                                                      \
#FIELD, ParamType::kInt, UNIT, LO, HI, {}, 0, DESC,                                      \
            [](const AppConfig& c) -> ParamValue { return static_cast<std::int64_t>(c.FIELD); }, \
            [](AppConfig& c, const ParamValue& v) {                                              \
                c.FIELD = static_cast<decltype(c.FIELD)>(std::get<std::int64_t>(v));             \
            } \
    }
#define RIFTLAB_DOUBLE(FIELD, UNIT, LO, HI, DESC)                                                               \
    ParamDescriptor {                                                                                           \
#FIELD, ParamType::kDouble, UNIT, LO, HI, {}, 0, DESC,                                                        \
            [](const AppConfig& c) -> ParamValue { return static_cast<double>(c.FIELD); },                            \
            [](AppConfig& c, const ParamValue& v) { c.FIELD = static_cast<decltype(c.FIELD)>(std::get<double>(v)); } \
    }
// A limit that is off when infinite (the field's default): the file and the UI show and take 0 for "off", since
// JSON has no infinity. 0 itself would reject everything, so it means nothing else.
#define RIFTLAB_LIMIT_OFF_AT_0(FIELD, UNIT, LO, HI, DESC)                                   \
    ParamDescriptor {                                                                       \
#FIELD, ParamType::kDouble, UNIT, LO, HI, {}, 0, DESC,                                    \
            [](const AppConfig& c) -> ParamValue { return std::isinf(c.FIELD) ? 0.0 : c.FIELD; }, \
            [](AppConfig& c, const ParamValue& v) {                                               \
                const double x = std::get<double>(v);                                             \
                c.FIELD = x == 0.0 ? std::numeric_limits<double>::infinity() : x;                 \
            } \
    }
#define RIFTLAB_STRING(FIELD, DESC)                                                                                  \
    ParamDescriptor {                                                                                                \
#FIELD, ParamType::kString, "", 0, 0,                                                                        \
            {}, 0, DESC,                                                                                             \
             [](const AppConfig& c)                                                                                  \
                  -> ParamValue { return c.FIELD; }, [](AppConfig & c,                                               \
                                                        const ParamValue& v) { c.FIELD = std::get<std::string>(v); } \
    }
#define RIFTLAB_ARRAY(FIELD, N, UNIT, LO, HI, DESC)                                                            \
    ParamDescriptor {                                                                                          \
#FIELD, ParamType::kDoubleArray, UNIT, LO, HI,                                                         \
            {}, N, DESC,                                                                                       \
             [](const AppConfig& c)                                                                            \
                  -> ParamValue { return c.FIELD; }, [](AppConfig & c,                                         \
                                                        const ParamValue&                                      \
                                                            v) { c.FIELD = std::get<std::vector<double>>(v); } \
    }

// Enums are stored by name: CHOICES lists the names, TO_NAME and FROM_NAME convert.
#define RIFTLAB_CHOICE(FIELD, CHOICES, TO_NAME, FROM_NAME, DESC)                             \
    ParamDescriptor {                                                                        \
#FIELD, ParamType::kChoice, "", 0, 0, CHOICES, 0, DESC,                                    \
            [](const AppConfig& c) -> ParamValue { return std::string(TO_NAME(c.FIELD)); },        \
            [](AppConfig& c, const ParamValue& v) { c.FIELD = FROM_NAME(std::get<std::string>(v)); } \
    }

const char* horizonModeName(HorizonMode m) { return m == HorizonMode::kFixed ? "fixed" : "photons"; }
HorizonMode horizonModeFromName(const std::string& s) {
    return s == "fixed" ? HorizonMode::kFixed : HorizonMode::kPhotons;
}
tracker::PredictorKind predictorFromNameOrDefault(const std::string& s) {
    return tracker::predictorFromName(s).value_or(tracker::PredictorKind::kAdaptive);
}
const char* scanName(render::ScanDirection s) {
    return s == render::ScanDirection::kLeftToRight ? "left_to_right" : "top_to_bottom";
}
render::ScanDirection scanFromName(const std::string& s) {
    return s == "left_to_right" ? render::ScanDirection::kLeftToRight : render::ScanDirection::kTopToBottom;
}

// The UI panels (paramGroups()), by index.
enum Group : std::size_t {
    kPredictorGroup,
    kAdaptiveGroup,
    kFilterGroup,
    kShownOrientationGroup,
    kBodyGroup,
    kDisplayGroup,
    kApplicationGroup,
    kMagCalibrationGroup,
    kGroupCount,
};

// The table as it is built: rows appended in the order of the file, --print-config and the UI, each with its panel.
struct Table {
    std::vector<ParamDescriptor> rows;
    void add(Group group, std::vector<ParamDescriptor> part) {
        for (ParamDescriptor& d : part) {
            d.group = group;
            rows.push_back(std::move(d));
        }
    }
};

// A parameter a first-time user should leave alone (a constant of the headset, a guard, an internal of the filter):
// the UI folds it under its panel's "Advanced" node.
ParamDescriptor advanced(ParamDescriptor d) {
    d.advanced = true;
    return d;
}

// The application and the demo's prediction horizon.
void appRows(Table& t) {
    t.add(kApplicationGroup,
          {
              // --- app ---
              RIFTLAB_BOOL(app.ui_visible, "show the tuning overlay at start (F1 toggles it)"),
              RIFTLAB_BOOL(
                  app.hud_visible,
                  "show the in-headset HUD (predictor, horizon, error, sample age, fps) at start (H toggles it)"),
              RIFTLAB_INT(app.headless_frames, "frames", 1, 1000000,
                          "frames a headless demo renders when --frames is not given"),
              RIFTLAB_DOUBLE(app.frame_rate_hz, "Hz", 1, 1000,
                             "frame rate of a headless run (simulated time per frame = 1 / rate)"),
              RIFTLAB_INT(app.window_width_px, "px", 64, 16384, "desktop window width"),
              RIFTLAB_INT(app.window_height_px, "px", 64, 16384, "desktop window height"),
              RIFTLAB_BOOL(app.fullscreen_on_rift,
                           "open full screen on a 1280x800 monitor (the Rift) when one is connected"),
              RIFTLAB_DOUBLE(app.plot_window_s, "s", 0.5, 120, "time span of the scrolling plots"),
              RIFTLAB_STRING(app.sim_scenario, "scenario of the simulated head that --source auto uses without a Rift"),
          });
    t.add(kPredictorGroup,
          {
              // --- horizon (the demo's prediction interval) ---
              RIFTLAB_CHOICE(horizon.mode, (std::vector<std::string>{"photons", "fixed"}), horizonModeName,
                             horizonModeFromName,
                             "predict to the time the photons are seen (frame timing), or a fixed interval"),
              RIFTLAB_DOUBLE(horizon.fixed_ms, "ms", 0, 200, "prediction interval in fixed mode"),
          });
}

// The predictors (tracker/predict: PredictionParams, AdaptivePredictorParams).
void predictRows(Table& t) {
    using tracker::predictorName;
    const std::vector<std::string> predictors = {"none", "velocity", "acceleration", "adaptive"};
    t.add(
        kPredictorGroup,
        {
            // --- prediction (tracker/predict: PredictionParams) ---
            RIFTLAB_CHOICE(prediction.kind, predictors, predictorName, predictorFromNameOrDefault,
                           "(1) none, (2) constant velocity, (3) constant acceleration, (4) adaptive (riftlab's)"),
            RIFTLAB_DOUBLE(prediction.max_horizon_s, "s", 0, 1, "horizons are clamped to this"),
            RIFTLAB_INT(prediction.velocity_window, "samples", 1, 128,
                        "(2),(3): Savitzky-Golay window for the angular velocity (1 = newest gyro sample)"),
            advanced(RIFTLAB_INT(prediction.velocity_order, "", 0, 6,
                                 "(2),(3): SG polynomial order for the angular velocity (< window)")),
            RIFTLAB_INT(prediction.accel_window, "samples", 2, 128, "(3): SG window for the angular acceleration"),
            advanced(RIFTLAB_INT(prediction.accel_order, "", 1, 6,
                                 "(3): SG polynomial order for the angular acceleration (< window)")),
            RIFTLAB_DOUBLE(prediction.accel_scale, "", 0, 2, "(3): scale on the acceleration term (0.5 = halved)"),
            RIFTLAB_BOOL(prediction.shorten_horizon,
                         "(2),(3): shorten the horizon for slow rotation (smooth schedule)"),
            RIFTLAB_DOUBLE(prediction.shorten_full_speed_rad_s, "rad/s", 0.001, 10,
                           "(2),(3): speed from which the full horizon is used"),
            RIFTLAB_DOUBLE(prediction.shorten_min_fraction, "", 0, 1, "(2),(3): fraction of the horizon kept at rest"),
        });
    t.add(kAdaptiveGroup,
          {
              // --- prediction.adaptive (tracker/predict: AdaptivePredictorParams) ---
              RIFTLAB_DOUBLE(prediction.adaptive.accel_window_s, "s", 0.002, 0.1,
                             "(4): window of the cubic SG fit for the angular acceleration and jerk"),
              RIFTLAB_DOUBLE(prediction.adaptive.jerk_gain, "", 0, 2, "(4): scale on the jerk term"),
              advanced(RIFTLAB_DOUBLE(
                  prediction.adaptive.still_speed_rad_s, "rad/s", 0, 1,
                  "(4): no prediction up to this speed (against jitter at rest; below jitter_speed_rad_s)")),
              advanced(RIFTLAB_DOUBLE(
                  prediction.adaptive.jitter_speed_rad_s, "rad/s", 0, 5,
                  "(4): the full horizon from this speed, a smooth ramp from still_speed_rad_s (0: always)")),
              advanced(RIFTLAB_DOUBLE(prediction.adaptive.max_speed_rad_s, "rad/s", 0, 100,
                                      "(4): head limit: the extrapolation never speeds up beyond this")),
              advanced(RIFTLAB_DOUBLE(prediction.adaptive.max_accel_rad_s2, "rad/s^2", 0, 1e4,
                                      "(4): head limit on the extrapolated angular acceleration")),
              advanced(RIFTLAB_DOUBLE(prediction.adaptive.max_jerk_rad_s3, "rad/s^3", 0, 1e6,
                                      "(4): head limit on the extrapolated angular jerk")),
              advanced(RIFTLAB_DOUBLE(
                  prediction.adaptive.secant_factor, "", 0, 100,
                  "(4): the acceleration term is at most this times the velocity change over the fit window")),
              RIFTLAB_DOUBLE(prediction.adaptive.feedback_tau_s, "s", 0, 2,
                             "(4): time constant of the error feedback (0: off)"),
              advanced(RIFTLAB_DOUBLE(prediction.adaptive.feedback_prior_rad2, "rad^2", 1e-12, 1e-2,
                                      "(4): pull of the error feedback towards gains of 1")),
              advanced(RIFTLAB_DOUBLE(prediction.adaptive.feedback_max_gain, "", 0, 5,
                                      "(4): upper clamp of the feedback gain on the acceleration term")),
          });
    t.add(kPredictorGroup,
          {
              // --- tracker (tracker/tracker.hpp: TrackerParams, besides its parts' params) ---
              advanced(RIFTLAB_INT(tracker.history_capacity, "poses", 2, 1000000,
                                   "poses kept for the orientation at a past time (about 4 s at 1 kHz by default)")),
          });
}

// The neck and torso models (tracker/body).
void bodyRows(Table& t) {
    t.add(kBodyGroup,
          {
              // --- neck (tracker/body: NeckModelParams, paper eq. 13) ---
              RIFTLAB_BOOL(neck.enabled, "move the eyes with the neck model (off: orientation only)"),
              RIFTLAB_DOUBLE(neck.neck_to_eye_vertical_m, "m", 0, 0.5, "neck pivot to centre eye, up (l_n of eq. 13)"),
              RIFTLAB_DOUBLE(neck.neck_to_eye_forward_m, "m", -0.2, 0.3, "neck pivot to centre eye, forward"),
              RIFTLAB_DOUBLE(neck.ipd_m, "m", 0.04, 0.09, "interpupillary distance"),
              RIFTLAB_DOUBLE(neck.eye_forward_offset_m, "m", -0.05, 0.05, "each eye ahead of the centre eye"),
              // --- torso (tracker/body: TorsoParams, paper eqs. 14-16) ---
              RIFTLAB_BOOL(torso.enabled, "estimate position with the two-link torso model"),
              RIFTLAB_DOUBLE(torso.torso_length_m, "m", 0.1, 1.2, "seat to neck pivot (l_t of eq. 14)"),
              advanced(RIFTLAB_DOUBLE(torso.gravity_m_s2, "m/s^2", 9.7, 9.9,
                                      "gravity subtracted from the world-frame accelerometer (local g)")),
              advanced(RIFTLAB_DOUBLE(torso.upright_gain_1_s, "1/s", 0, 5,
                                      "pull of the torso estimate back to upright (0 = paper)")),
              advanced(RIFTLAB_DOUBLE(torso.velocity_damping_1_s, "1/s", 0, 10,
                                      "leak of the integrated head velocity (0 = paper)")),
              advanced(RIFTLAB_DOUBLE(torso.max_lean_rad, "rad", 0, 1.6, "torso tilt from vertical is clamped")),
          });
}

// The renderer, the frame timing and the shown orientation.
void displayRows(Table& t) {
    t.add(kDisplayGroup,
          {
              // --- stereo (render/stereo_math: StereoParams) ---
              RIFTLAB_BOOL(stereo.ipd_enabled, "stereo parallax (off: both eyes at the centre eye)"),
              RIFTLAB_BOOL(stereo.distortion_enabled, "barrel distortion for the DK1 lenses"),
              RIFTLAB_BOOL(stereo.chroma_enabled, "chromatic aberration correction"),
              RIFTLAB_BOOL(stereo.timewarp_enabled,
                           "re-read the pose just before the distortion pass and rotate the image"),
              RIFTLAB_BOOL(stereo.timewarp_per_scanline, "timewarp interpolated between the first and last scan line"),
              advanced(RIFTLAB_DOUBLE(stereo.z_near_m, "m", 0.001, 10, "near clipping plane")),
              advanced(RIFTLAB_DOUBLE(stereo.z_far_m, "m", 1, 1e6, "far clipping plane (beyond the near plane)")),
              RIFTLAB_DOUBLE(stereo.render_target_scale, "", 0.25, 2, "extra factor on the eye buffer size"),
              // --- timing (render/frame_timing: FrameTimingParams) ---
              advanced(RIFTLAB_DOUBLE(timing.vsync_period_s, "s", 0.002, 0.1, "display frame period")),
              advanced(RIFTLAB_DOUBLE(timing.scanout_s, "s", 0, 0.1, "first to last scan line")),
              advanced(RIFTLAB_DOUBLE(timing.pixel_switch_s, "s", 0, 0.05,
                                      "from a row being scanned to its pixels being seen")),
              advanced(RIFTLAB_CHOICE(
                  timing.scan, (std::vector<std::string>{"top_to_bottom", "left_to_right"}), scanName, scanFromName,
                  "scan-out order: rows top to bottom (DK1, both eyes at once) or left eye first (rotated panel)")),
          });
    t.add(kShownOrientationGroup,
          {
              // --- display (tracker/fusion/display_orientation: DisplayParams) ---
              RIFTLAB_DOUBLE(display.correction_still_deg_s, "deg/s", 0, 10,
                             "largest correction of the shown orientation while the head is still"),
              RIFTLAB_DOUBLE(display.correction_speed_fraction, "", 0, 0.5,
                             "added to it: this fraction of the head's angular speed while it turns"),
              RIFTLAB_DOUBLE(display.correction_max_deg_s, "deg/s", 0, 30,
                             "cap on the correction speed of the shown orientation"),
              RIFTLAB_DOUBLE(display.correction_gyro_margin, "", 0, 0.1,
                             "taken off it: this fraction of the head's angular speed, left for the gyro's own "
                             "scale error"),
              advanced(
                  RIFTLAB_DOUBLE(display.settle_s, "s", 0, 1,
                                 "after the first sample the shown orientation follows the filter exactly this long")),
          });
}

// The filter's switches, calibration, tilt correction and gyro bias (tracker/fusion: FusionParams).
void fusionFilterRows(Table& t) {
    t.add(
        kFilterGroup,
        {
            // --- fusion (tracker/fusion: FusionParams) ---
            RIFTLAB_BOOL(fusion.mag_enabled, "use the magnetometer for yaw correction (paper sec. 6)"),
            RIFTLAB_BOOL(fusion.tilt_enabled, "gravity tilt correction (paper sec. 5)"),
            RIFTLAB_BOOL(fusion.rest_bias_enabled, "learn the gyro bias while at rest"),
            RIFTLAB_BOOL(fusion.mag_auto_calibration, "collect the SDK's 4-point hard-iron fit while in use"),
            advanced(RIFTLAB_DOUBLE(
                fusion.mag_four_point.min_angle_rad, "rad", 0.01, 3.1416,
                "4-point fit: each point's orientation differs from the earlier points' by more than this")),
            advanced(RIFTLAB_DOUBLE(
                fusion.mag_four_point.min_separation_rel, "", 0.01, 2,
                "4-point fit: least field difference between points and of the 4th from the others' plane, "
                "fraction of the field")),
            advanced(RIFTLAB_DOUBLE(
                fusion.mag_four_point.max_radius_change_rel, "", 0, 10,
                "4-point fit: refused when its radius differs from the mean raw field by more (fraction)")),
            RIFTLAB_DOUBLE(fusion.accel_lowpass_tau_s, "s", 0.01, 60,
                           "time constant of the eq. (9) accelerometer average"),
            RIFTLAB_DOUBLE(fusion.tilt_tau_s, "s", 0, 600,
                           "tilt gain alpha = dt / tau towards the average (0: alpha = 1)"),
            advanced(RIFTLAB_LIMIT_OFF_AT_0(
                fusion.accel_reject_norm_rel, "", 0, 10,
                "samples whose norm differs from g by more than this fraction are kept out of the average (0: off)")),
            advanced(RIFTLAB_LIMIT_OFF_AT_0(fusion.accel_reject_spike_m_s2, "m/s^2", 0, 1000,
                                            "samples farther than this from the average are kept out of it (0: off)")),
            advanced(RIFTLAB_DOUBLE(fusion.bias_clip_rad_s, "rad/s", 0, 0.5, "limit of the gyro bias")),
            advanced(RIFTLAB_DOUBLE(fusion.rest_filter_tau_s, "s", 0, 10,
                                    "low-pass of the gyro and accelerometer the rest detector tests (0: none)")),
            advanced(RIFTLAB_DOUBLE(fusion.rest_gyro_threshold_rad_s, "rad/s", 0.001, 1,
                                    "gyro deviation limit for 'at rest'")),
            advanced(RIFTLAB_DOUBLE(fusion.rest_accel_threshold_m_s2, "m/s^2", 0.01, 5,
                                    "accelerometer deviation limit for 'at rest'")),
            advanced(RIFTLAB_DOUBLE(fusion.rest_min_time_s, "s", 0, 60,
                                    "rest must last this long before the bias is learned")),
            advanced(RIFTLAB_DOUBLE(fusion.rest_mag_threshold_rad, "rad", 0, 0.5,
                                    "the field's direction must stay within this angle for 'at rest' (0: not tested)")),
            advanced(RIFTLAB_DOUBLE(fusion.rest_bias_change_rad_s, "rad/s", 0.0001, 0.5,
                                    "at rest the low-passed gyro must be within this of the bias estimate")),
            advanced(RIFTLAB_DOUBLE(fusion.rest_delay_s, "s", 0, 1.2,
                                    "the bias at rest is read from the low-passed gyro this long ago")),
            RIFTLAB_BOOL(fusion.motion_bias_enabled,
                         "estimate the gyro bias in motion from the tilt and yaw residuals (VQF)"),
            advanced(RIFTLAB_DOUBLE(fusion.bias_sigma_init_rad_s, "rad/s", 1e-5, 0.5, "prior sd of the gyro bias")),
            advanced(RIFTLAB_DOUBLE(fusion.bias_forgetting_time_s, "s", 1, 100000,
                                    "the bias covariance grows by (0.1 deg/s)^2 in this time")),
            advanced(RIFTLAB_DOUBLE(fusion.bias_sigma_motion_rad_s, "rad/s", 1e-5, 0.5,
                                    "steady sd of the bias learned from the tilt residual")),
            advanced(RIFTLAB_DOUBLE(fusion.bias_sigma_rest_rad_s, "rad/s", 1e-5, 0.5,
                                    "steady sd of the bias learned at rest")),
            advanced(RIFTLAB_DOUBLE(fusion.bias_mag_interval_s, "s", 0.05, 60,
                                    "interval of the heading residual's means whose slope gives the bias about up")),
            advanced(
                RIFTLAB_DOUBLE(fusion.bias_update_interval_s, "s", 0, 1,
                               "the bias update runs at most this often, on the summed interval (0: every sample)")),
            advanced(RIFTLAB_DOUBLE(fusion.bias_sigma_mag_rad_s, "rad/s", 1e-5, 0.5, "sd of one such slope")),
        });
}

// The filter's yaw correction and the stored magnetometer calibration.
void fusionYawRows(Table& t) {
    t.add(
        kFilterGroup,
        {
            // --- fusion, yaw correction ---
            RIFTLAB_DOUBLE(fusion.mag_tau_s, "s", 0.1, 1000, "yaw gain alpha_2 = dt / tau (eq. 12)"),
            advanced(RIFTLAB_DOUBLE(fusion.mag_norm_threshold_rel, "", 0.001, 1,
                                    "relative field-norm change counted as a magnetic disturbance")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_dip_threshold_rad, "rad", 0.001, 1.6,
                                    "dip-angle change counted as a magnetic disturbance")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_current_tau_s, "s", 0.001, 10,
                                    "low-pass of the field norm and dip before they are compared with the reference")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_ref_tau_s, "s", 0.1, 1000,
                                    "how fast the undisturbed reference norm and dip follow the field")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_new_time_s, "s", 0.1, 600,
                                    "steady motion needed before a new (changed) field is accepted")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_new_first_time_s, "s", 0.1, 600,
                                    "steady readings needed before the very first field is accepted")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_new_min_gyro_rad_s, "rad/s", 0, 10,
                                    "rotation speed from which time counts towards accepting a new field")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_max_rejection_time_s, "s", 1, 3600,
                                    "after this much continuous rejection a steady new field is accepted faster")),
            advanced(RIFTLAB_DOUBLE(
                fusion.mag_min_horizontal_rel, "", 0, 1,
                "horizontal part of the field (fraction of its norm) below which heading is not corrected")),
            RIFTLAB_BOOL(fusion.mag_online_hard_iron,
                         "estimate the hard iron on line from the tracked orientation and apply it when significant"),
            advanced(RIFTLAB_DOUBLE(fusion.mag_online.tau_s, "s", 1, 3600,
                                    "window (forgetting time) of the on-line hard-iron fit")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_online.min_time_s, "s", 0, 3600,
                                    "readings needed before the on-line fit is used")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_online.min_spread, "", 0, 1,
                                    "rotation spread (two axes) the on-line fit needs, 0 none to 1 all orientations")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_online.min_spread_misfit, "", 0, 1,
                                    "the smaller spread enough when the applied offset does not explain the readings")),
            advanced(
                RIFTLAB_DOUBLE(fusion.mag_online.max_residual_rel, "", 0, 1,
                               "RMS residual of the on-line fit (fraction of the field) above which it is not used")),
            advanced(RIFTLAB_DOUBLE(
                fusion.mag_online.ridge, "", 1e-6, 1,
                "pull of the on-line fit towards the applied offset where rotation does not observe it")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_online_solve_interval_s, "s", 0, 60,
                                    "time between solves of the on-line fit (0: at every reading)")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_online_min_offset_rel, "", 0, 10,
                                    "the on-line offset is applied only above this fraction of the field")),
            advanced(RIFTLAB_DOUBLE(fusion.mag_online_reset_rel, "", 0, 10,
                                    "a change of the applied offset above this fraction of the field re-finds north")),
            advanced(RIFTLAB_INT(fusion.mag_startup_slow_readings, "readings", 0, 100000,
                                 "the start-up heading's first readings are taken only while the head turns slowly")),
            advanced(RIFTLAB_DOUBLE(
                fusion.mag_startup_slow_max_s, "s", 0, 3600,
                "for at most this long after north is taken; then every reading counts (a head never slow)")),
            advanced(RIFTLAB_DOUBLE(
                fusion.mag_recover_time_s, "s", 0, 60,
                "after a disturbance the field must stay undisturbed this long before it corrects yaw again")),
            advanced(
                RIFTLAB_DOUBLE(fusion.mag_reconverge_after_s, "s", 0, 3600,
                               "after a disturbance this long the heading is found again with the start-up 1/n gains")),
            advanced(
                RIFTLAB_DOUBLE(fusion.mag_reconverge_samples, "", 0, 100000,
                               "n the 1/n gains start from when the heading is found again (0: off, alpha_2 only)")),
            advanced(
                RIFTLAB_DOUBLE(fusion.yaw_reference_radius_rad, "rad", 0.05, 3.1416,
                               "a yaw reference point applies within this angle of its orientation (pi: one global)")),
            advanced(RIFTLAB_INT(fusion.yaw_max_references, "", 1, 10000, "most yaw reference points kept")),
            advanced(RIFTLAB_INT(
                fusion.mag_north_readings, "readings", 1, 100000,
                "the first north's readings: their turn is the frame's choice (the display's heading origin)")),
            advanced(RIFTLAB_DOUBLE(fusion.max_dt_s, "s", 0.001, 1,
                                    "a longer gap in the samples is a reconnect: the orientation is taken again")),
            advanced(
                RIFTLAB_DOUBLE(fusion.gap_reacquire_s, "s", 0, 60,
                               "after a reconnect, the display keeps its offset to the filter this long (0: for the "
                               "reconnect's sample only)")),
            advanced(RIFTLAB_DOUBLE(
                fusion.correction_interval_s, "s", 0, 1,
                "the tilt and yaw corrections run at most this often, on the summed interval (0: every sample)")),
        });
    t.add(kMagCalibrationGroup,
          {
              // --- magnetometer calibration (written by `riftlab calibrate`) ---
              RIFTLAB_BOOL(mag_calibration.valid, "a calibration has been accepted"),
              RIFTLAB_ARRAY(mag_calibration.offset, 3, "gauss", -10, 10,
                            "hard-iron offset subtracted from the raw field"),
              RIFTLAB_ARRAY(mag_calibration.matrix, 9, "", -100, 100,
                            "soft-iron correction, row-major 3x3 (corrected = M (raw - offset))"),
              RIFTLAB_DOUBLE(mag_calibration.residual, "gauss", 0, 10, "RMS residual of the accepted fit"),
          });
}

#undef RIFTLAB_BOOL
#undef RIFTLAB_CHOICE
#undef RIFTLAB_INT
#undef RIFTLAB_DOUBLE
#undef RIFTLAB_STRING
#undef RIFTLAB_ARRAY
#undef RIFTLAB_LIMIT_OFF_AT_0

std::vector<ParamDescriptor> buildDescriptors() {
    Table t;
    for (auto rows : {appRows, predictRows, bodyRows, displayRows, fusionFilterRows, fusionYawRows}) rows(t);
    return std::move(t.rows);
}

}  // namespace

const std::vector<ParamGroup>& paramGroups() {
    static const std::vector<ParamGroup> groups = [] {
        std::vector<ParamGroup> g(kGroupCount);
        g[kPredictorGroup] = {"Predictor", true, false};
        g[kAdaptiveGroup] = {"Predictor (4) adaptive", false, false};
        g[kFilterGroup] = {"Filter", true, false};
        g[kShownOrientationGroup] = {"Shown orientation (correction bound)", false, false};
        g[kBodyGroup] = {"Neck and torso, IPD", false, false};
        g[kDisplayGroup] = {"Display", true, false};
        g[kApplicationGroup] = {"Application", false, false};
        g[kMagCalibrationGroup] = {"Magnetometer calibration", false, true};
        return g;
    }();
    return groups;
}

const std::vector<ParamDescriptor>& paramDescriptors() {
    static const std::vector<ParamDescriptor> table = buildDescriptors();
    return table;
}

const ParamDescriptor* findParam(std::string_view key) {
    for (const ParamDescriptor& d : paramDescriptors()) {
        if (d.key == key) return &d;
    }
    return nullptr;
}

const std::vector<RenamedKey>& renamedKeys() {
    // Until the keys were the field paths (issue 30): the predictor's section was "predict" (its kind "method"), the
    // renderer's "render" (StereoParams, the field `stereo`). By rule: every prediction.* and stereo.* key.
    static const std::vector<RenamedKey> renamed = [] {
        std::vector<RenamedKey> r;
        for (const ParamDescriptor& d : paramDescriptors()) {
            if (d.key == "prediction.kind") {
                r.push_back({"predict.method", d.key});
            } else if (d.key.rfind("prediction.", 0) == 0) {
                r.push_back({"predict." + d.key.substr(11), d.key});
            } else if (d.key.rfind("stereo.", 0) == 0) {
                r.push_back({"render." + d.key.substr(7), d.key});
            }
        }
        return r;
    }();
    return renamed;
}

std::string currentKey(std::string_view key) {
    for (const RenamedKey& r : renamedKeys()) {
        if (r.old_key == key) return r.key;
    }
    return std::string(key);
}

const std::vector<ConfigFieldExclusion>& configFieldExclusions() {
    static const std::vector<ConfigFieldExclusion> exclusions = {
        {"fusion.gyro_calibration",
         "gyro scale matrix and temperature bias table of one sensor: no command measures them (the rest bias is "
         "learned on line); a 3x3 matrix and a table, not tuning values"},
        {"fusion.mag_calibration",
         "set from the mag_calibration.* rows (the fit `riftlab calibrate` stores) by "
         "trackerParams()"},
        {"stereo.optics",
         "lens and panel constants of the headset: from the DK1's display report (or its defaults), "
         "not the user's"},
        {"stereo.ipd_m", "one IPD for the eyes and the renderer: set from neck.ipd_m"},
    };
    return exclusions;
}

tracker::TrackerParams trackerParams(const AppConfig& c) {
    tracker::TrackerParams p;
    p.fusion = c.fusion;
    p.display = c.display;
    p.prediction = c.prediction;
    p.neck = c.neck;
    p.torso = c.torso;
    p.history_capacity = c.tracker.history_capacity;
    if (c.mag_calibration.valid) {  // the fit `riftlab calibrate` or the wizard stored
        const auto& m = c.mag_calibration;
        p.fusion.mag_calibration.hard_iron = Eigen::Vector3d(m.offset[0], m.offset[1], m.offset[2]);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) p.fusion.mag_calibration.soft_iron(i, j) = m.matrix[std::size_t(3 * i + j)];
        }
    }
    return p;
}

}  // namespace riftlab::app
