// Orientation filter of the paper (secs. 3-6): gyro integration on unit quaternions, tilt correction from gravity,
// yaw correction from the magnetometer. Frames: world_from_imu (frames.hpp). Units: SI, angles in rad; the
// magnetometer in its own unit (every mag threshold is relative to a learned reference field norm).
//
// Each step, in the paper's structure with each part done as the literature recommends (VQF, Laidig & Seel 2023):
//  1. gyro calibration, eq. (4), and the on-line bias estimate are removed from the rate;
//  2. eqs. (1)-(2): q <- q * q(w, |w| dt), right multiplication (body-frame rate), renormalised;
//  3. tilt, eqs. (8)-(10): the accelerometer rotated to the world frame is averaged (eq. 9) by a 2nd-order
//     Butterworth low-pass in that almost-inertial frame; samples far from g or far from the average are rejected;
//     q <- q(t, -alpha phi) * q about the horizontal tilt axis t towards the averaged vector;
//  4. yaw, eqs. (11)-(12): the calibrated magnetometer rotated to the world frame is compared in the horizontal
//     plane with the heading stored in the nearest reference point (references scattered over SO(3), or one global
//     reference: FusionParams::yaw_reference_radius_rad), with a vertical consistency (dip) check and norm/dip
//     disturbance rejection;
//  5. gyro bias: at rest (low-passed gyro/accel deviations under thresholds for a minimum time) the bias follows
//     the low-passed gyro; never from the corrections.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <vector>

#include "tracker/calibration/gyro_calibration.hpp"
#include "tracker/calibration/mag_calibration.hpp"
#include "tracker/calibration/online_hard_iron.hpp"
#include "tracker/imu_sample.hpp"
#include "tracker/units.hpp"

namespace riftlab::tracker {

struct FusionParams {
    // --- which corrections run (for the paper's Fig. 7: none / tilt / tilt + yaw) ---
    bool mag_enabled = true;   // use the magnetometer for yaw correction
    bool tilt_enabled = true;  // gravity tilt correction
    // Learn the gyro bias while at rest. The bias comes from the gyro alone, never from the tilt or yaw
    // corrections: a correction read as bias would turn every later view.
    bool rest_bias_enabled = true;

    // --- calibration ---
    calibration::GyroCalibrationParams gyro_calibration;  // K, b, temperature table
    calibration::MagCalibration mag_calibration;          // hard/soft iron
    bool mag_auto_calibration = false;                    // collect the SDK's 4-point hard-iron fit while in use
    calibration::FourPointParams mag_four_point;          // its separation rules
    // On-line hard-iron estimate from the tracked orientation (calibration/online_hard_iron.hpp), applied on top of
    // mag_calibration once the head has turned about two axes and the readings fit it: an uncalibrated or badly
    // calibrated DK1 magnetometer (offsets of the order of the earth field) then gives consistent headings.
    bool mag_online_hard_iron = true;
    calibration::OnlineHardIronParams mag_online;  // its window and acceptance tests
    double mag_online_solve_interval_s = 1.0;      // s between solves
    // The on-line offset is applied only when it exceeds this fraction of the field: on a calibrated sensor the
    // fit's own error is a few percent (docs/orientation.md), so smaller offsets would only add that error.
    double mag_online_min_offset_rel = 0.1;
    // A change of the applied offset larger than this fraction of the field restarts the yaw references: north is
    // taken again from the newly calibrated field, with the 1/n gains from n = mag_reconverge_samples.
    double mag_online_reset_rel = 0.05;
    // The start-up heading's first readings are taken only while the head turns slower than
    // mag_new_min_gyro_rad_s (an uncalibrated offset makes the heading a reading gives change with orientation),
    // this many of them; 0 = off.
    int mag_startup_slow_readings = 300;
    // s after north is taken for which the start-up heading waits for those slow readings; after it every reading
    // counts, so a head that is never slow (moved at once) is not left to drift (cross-validated:
    // docs/orientation.md).
    double mag_startup_slow_max_s = 7.0;

    // --- tilt correction ---
    double accel_lowpass_tau_s = 3.0;  // s, time constant of the eq. (9) average (2nd-order Butterworth)
    double tilt_tau_s = 0.0;           // s, alpha = dt / tilt_tau_s towards the average; 0 = alpha 1
    // Rejection of samples far from g (| |a|/g - 1 | above this) and of samples farther than accel_reject_spike_m_s2
    // from the average; infinite = off. Any rejection biases the eq. (9) average (it drops one side of each
    // acceleration; docs/orientation.md), and the average already removes linear acceleration.
    double accel_reject_norm_rel = std::numeric_limits<double>::infinity();
    double accel_reject_spike_m_s2 = std::numeric_limits<double>::infinity();

    // --- gyro bias ---
    double bias_clip_rad_s = 2.0 * kDegToRad;            // rad/s, |bias| limit
    double rest_filter_tau_s = 0.5;                      // s, low-pass of the rest detector
    double rest_gyro_threshold_rad_s = 2.0 * kDegToRad;  // rad/s, gyro deviation limit at rest
    double rest_accel_threshold_m_s2 = 0.5;              // m/s^2, accel deviation limit at rest
    double rest_min_time_s = 1.5;                        // s, rest must last this long before the bias is learned
    // A slow pan (1-2 deg/s) turns the gyro steadily, which the gyro's deviation from its low-pass cannot tell from
    // a bias. So at rest the low-passed gyro must also be within rest_bias_change_rad_s of the current bias
    // estimate (rad/s; or within 3 sd of it, while it is that uncertain), and the magnetometer (when it reads) must
    // keep still: the angle between its low-passed reading and the one at the rest's start below
    // rest_mag_threshold_rad (rad; a yaw turns the field by cos(dip) of the angle; docs/orientation.md).
    double rest_bias_change_rad_s = 0.5 * kDegToRad;
    double rest_mag_threshold_rad = 0.5 * kDegToRad;
    // The bias at rest is read from the low-passed gyro this long ago (s, at most 1.2), and only while the
    // rest has lasted rest_min_time_s beyond that: a movement that starts slowly ends the rest before its first second
    // reaches the bias.
    double rest_delay_s = 1.0;
    // Bias in motion (VQF, Laidig & Seel 2023, sec. 3.3): the residual of the tilt correction (horizontal axes) and
    // of the magnetometer's drift correction (vertical axis) are read as the low-passed world-frame bias, a Kalman
    // update on the bias with its own covariance.
    bool motion_bias_enabled = true;
    double bias_sigma_init_rad_s = 0.5 * kDegToRad;    // rad/s, prior sd of the bias
    double bias_forgetting_time_s = 100.0;             // s, the covariance grows by (0.1 deg/s)^2 in this time
    double bias_sigma_motion_rad_s = 0.1 * kDegToRad;  // rad/s, steady sd in motion (tilt residual)
    // About world up only the magnetometer sees the bias: the heading error with the yaw corrections added back
    // drifts at the remaining bias (its slope between means over bias_mag_interval_s, s); bias_sigma_mag_rad_s: sd
    // of one such slope, rad/s.
    double bias_mag_interval_s = 1.0;
    // s, the bias update runs at most this often, on the summed interval (the residuals are summed in between;
    // docs/orientation.md, "Cost").
    double bias_update_interval_s = 0.1;
    double bias_sigma_mag_rad_s = 0.5 * kDegToRad;
    double bias_sigma_rest_rad_s = 0.03 * kDegToRad;  // rad/s, steady sd at rest

    // --- yaw correction ---
    double mag_tau_s = 20.0;              // s, alpha_2 = dt / mag_tau_s (cross-validated: docs/orientation.md)
    double mag_norm_threshold_rel = 0.1;  // relative norm change counted as a disturbance
    double mag_dip_threshold_rad = 10.0 * kDegToRad;  // dip change counted as a disturbance
    double mag_current_tau_s = 0.05;                  // s, low-pass of norm and dip before comparing them
    double mag_ref_tau_s = 20.0;                      // s, how fast the undisturbed reference norm/dip follow
    double mag_new_time_s = 20.0;                     // s, of steady motion before a new field is accepted
    // s, the same for the very first field (docs/orientation.md, "Cross-validated defaults")
    double mag_new_first_time_s = 2.0;
    double mag_new_min_gyro_rad_s = 20.0 * kDegToRad;  // rad/s, motion needed to count that time
    double mag_max_rejection_time_s = 60.0;  // s, after this much rejection a steady new field is taken faster
    double mag_min_horizontal_rel = 0.05;    // horizontal part of the field below this fraction: no heading
    // A field that only passes the norm and dip tests for moments during a disturbance (a magnet attached to the
    // head sweeps through the reference's norm and dip as the head turns) must not correct yaw: after a
    // disturbance the field has to stay undisturbed this long (s) before it is used again (docs/orientation.md).
    double mag_recover_time_s = 1.5;
    // After a disturbance longer than this (s) the heading is found again with the start-up gains 1/n, n starting
    // at mag_reconverge_samples (corrections; 0 = off).
    double mag_reconverge_after_s = 10.0;
    double mag_reconverge_samples = 100.0;
    // Reference points (paper sec. 6): a reference applies within this angle of its orientation. pi =
    // one global reference (best with a calibrated magnetometer); 0.5 rad = the paper's scattered references,
    // robust to uncalibrated hard iron.
    double yaw_reference_radius_rad = kPi;
    int yaw_max_references = 200;  // references stored at most (a reading with none near and no room is not used)

    // Where the magnetic north is first taken, the first readings' turn of the world is the choice of frame, not a
    // correction: the yaw corrections of the first mag_north_readings readings are
    // reported as FusionDiagnostics::yaw_north_rad (the display's heading origin takes them). Every later correction
    // (the 1/n mean going on, alpha_2, re-finding, new references) is a correction of the estimate.
    int mag_north_readings = 50;

    // A gap in the samples longer than max_dt_s (s; an unplug and replug, a stalled reader) is a
    // reconnect: the head may have turned any amount, so the orientation is taken again (tilt from the accelerometer,
    // its average restarted; the heading re-found from the magnetometer with the 1/n gains from n = 1 once north is
    // known); the bias, calibration and field are kept. The reconnect's sample (the re-taken tilt and that
    // sample's heading), and the samples of gap_reacquire_s after it (s), are the re-acquisition
    // (FusionDiagnostics::reacquiring), not drift; every later correction, the 1/n mean going on and the restarted
    // tilt average included, reaches the view through the display's bound.
    double max_dt_s = 0.1;
    double gap_reacquire_s = 0.0;
    // s, the tilt and yaw corrections run at most this often (on the accumulated dt; the accel average is updated
    // every sample); 0 = every sample. Saves most of their cost at 1 kHz.
    double correction_interval_s = 0.01;
};

// One magnetometer reference point (paper sec. 6).
struct MagReference {
    Eigen::Quaterniond world_from_imu = Eigen::Quaterniond::Identity();  // orientation when it was stored
    double heading_rad = 0.0;  // horizontal mag heading (east of -Z) in the world frame stored with it
    double heading_sin = 0.0;  // sin and cos of heading_rad (kept with it)
    double heading_cos = 1.0;
    int score = 0;  // consistency score (+ on agreement, - on vertical disagreement)
};

struct FusionState {
    Eigen::Quaterniond world_from_imu = Eigen::Quaterniond::Identity();
    Eigen::Vector3d gyro_bias_imu = Eigen::Vector3d::Zero();  // rad/s, on-line bias estimate (after eq. 4)
    double t_s = 0.0;                                         // time of the last sample, s
    bool initialized = false;
    double run_time_s = 0.0;  // s since the first sample

    // Tilt: Butterworth states of the world-frame accel average (m/s^2) and the averaging start-up.
    Eigen::Vector3d acc_lp_s0 = Eigen::Vector3d::Zero();
    Eigen::Vector3d acc_lp_s1 = Eigen::Vector3d::Zero();
    Eigen::Vector3d acc_lp_world = Eigen::Vector3d::Zero();  // m/s^2, the current average
    Eigen::Vector3d acc_init_sum = Eigen::Vector3d::Zero();
    double acc_init_time_s = 0.0;  // s averaged so far during start-up (until accel_lowpass_tau_s)
    bool acc_lp_ready = false;
    double tilt_pending_dt_s = 0.0;  // s since the last tilt correction
    double mag_pending_dt_s = 0.0;   // s since the last yaw step
    double mag_skipped_dt_s = 0.0;   // s of samples without a mag reading since the last one

    // Rest detection.
    Eigen::Vector3d rest_gyro_lp = Eigen::Vector3d::Zero();  // rad/s
    Eigen::Vector3d rest_acc_lp = Eigen::Vector3d::Zero();   // m/s^2
    bool rest_lp_ready = false;
    double rest_time_s = 0.0;                                  // s of continuous rest
    Eigen::Vector3d rest_mag_lp = Eigen::Vector3d::Zero();     // mag unit, low-passed reading (imu frame)
    Eigen::Vector3d rest_mag_start = Eigen::Vector3d::Zero();  // its value when the current rest began
    bool rest_mag_ready = false;
    std::array<Eigen::Vector3d, 128> rest_gyro_hist{};  // rest_gyro_lp at each bias update, a ring
    int rest_gyro_hist_next = 0;                        // where the next one goes
    int rest_gyro_hist_count = 0;                       // entries since the rest began

    // Bias Kalman filter (VQF): covariance (rad/s)^2, and the low-passes of R = world_from_imu and of R b for the
    // tilt residual (2nd-order, accel_lowpass_tau_s; [0] output, [1], [2] states) and the yaw residual (1st-order,
    // mag_tau_s), world frame.
    Eigen::Matrix3d bias_p = Eigen::Matrix3d::Zero();
    double bias_p_max3_sq = 0.0;  // (3 sd)^2 of the least certain axis, (rad/s)^2, for the rest test per sample
    bool bias_ready = false;
    Eigen::Matrix3d bias_r_lp[3] = {Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()};
    Eigen::Vector3d bias_rb_lp[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    bool bias_lp_ready = false;
    // The turn about up the low-passes above still owe (cos, sin of the summed yaw corrections since the last bias
    // update; Fusion::flushBiasLpTurn applies it).
    double bias_lp_turn_c = 1.0;
    double bias_lp_turn_s = 0.0;
    // The yaw residual: the heading error plus every yaw correction since the anchor (rad), averaged over
    // bias_mag_interval_s with the up row of R and the time; the previous interval's mean to take the slope from.
    double yaw_corr_sum_rad = 0.0;
    Eigen::Vector3d yaw_field_world = Eigen::Vector3d::Zero();  // the last used reading, world frame (0: none)
    double yaw_eu_sum = 0.0, yaw_eu_t_sum = 0.0;
    Eigen::Vector3d yaw_eu_r_sum = Eigen::Vector3d::Zero();
    long yaw_eu_n = 0;
    double yaw_eu_interval_s = 0.0;
    double yaw_eu_prev = 0.0, yaw_eu_prev_t = 0.0;
    Eigen::Vector3d yaw_eu_prev_r = Eigen::Vector3d::Zero();
    bool yaw_eu_prev_valid = false;
    int yaw_eu_intervals = 0;      // intervals completed since the anchor
    bool yaw_slope_ready = false;  // a slope waits for the next bias update
    double yaw_slope_rad_s = 0.0;
    Eigen::Vector3d yaw_slope_r = Eigen::Vector3d::Zero();
    Eigen::Vector3d tilt_corr_world = Eigen::Vector3d::Zero();  // rad, rotation vector of the tilt corrections since
                                                                // the last bias update
    double bias_corr_dt_s = 0.0;                                // s since the last bias update

    int north_readings = 0;  // readings used since north was taken (booked as the frame's choice)
    // The north readings in the fit frame (yaw corrections left out): sum R, sum R m, m after the static
    // calibration, to rebook the frame when the on-line offset changes; the yaw booked so far and the reference
    // heading it was booked against.
    Eigen::Matrix3d north_sum_r = Eigen::Matrix3d::Zero();
    Eigen::Vector3d north_sum_rm = Eigen::Vector3d::Zero();
    double north_booked_rad = 0.0;
    double north_ref_heading_rad = 0.0;
    bool north_sums_ready = false;  // the first north's readings are complete
    double reacquire_left_s = 0.0;  // s of re-acquisition left after a gap

    // Magnetometer.
    double mag_ref_norm = 0.0;     // learned undisturbed field norm, mag unit (0 = none yet)
    double mag_ref_dip_rad = 0.0;  // learned dip (angle below horizontal), rad
    double mag_norm_lp = 0.0;      // low-passed current norm
    double mag_dip_lp_rad = 0.0;   // low-passed current dip
    double mag_candidate_norm = 0.0;
    double mag_candidate_dip_rad = 0.0;
    double mag_candidate_time_s = 0.0;
    double mag_reject_time_s = 0.0;   // s of current rejection
    double mag_clear_time_s = 0.0;    // s the field has been undisturbed since the last disturbance
    double mag_episode_s = 0.0;       // s since the field was last used (disturbance plus hysteresis)
    bool mag_disturbed = true;        // true until a reference field exists
    double mag_init_k = 1.0;          // start-up gain 1/n of the heading (0 when done)
    double heading_offset_rad = 0.0;  // recenterYaw(): world heading of magnetic north
    double mag_north_taken_s = 0.0;   // s, run time when the first reference of the current field was stored
    bool mag_north_defined = false;   // the first reference (magnetic north) has been stored
    bool mag_north_finding = false;   // north was (re)taken and the 1/n start-up gains are still above alpha_2
    std::vector<MagReference> mag_references;
    calibration::MagCalibration mag_auto_calibration;  // from the 4-point collector, when enabled
    bool mag_auto_calibrated = false;
    calibration::OnlineHardIronState mag_online;                     // sums of the on-line hard-iron fit
    Eigen::Vector3d mag_online_hard_iron = Eigen::Vector3d::Zero();  // mag unit, the applied on-line offset
    bool mag_online_applied = false;
    double mag_online_misfit_s = 0.0;  // s the on-line fit's window has not fitted the readings
    // s left after a reconnect in which the window is started afresh if the applied model stops fitting it (the
    // readings after an unseen turn may sit a few degrees off those before; 0: none)
    double mag_online_gap_watch_s = 0.0;
    bool mag_model_fits = false;           // the last on-line solve found the readings consistent with one earth field
                                           // under the applied offset
    bool mag_startup_done = false;         // the start-up 1/n heading is complete
    double mag_online_solve_dt_s = 0.0;    // s since the last solve
    double mag_online_pending_dt_s = 0.0;  // s since the last reading given to the fit
    // The inverse of all yaw corrections applied (a rotation about up): the on-line fit's frame leaves them out.
    Eigen::Quaterniond mag_fit_from_world = Eigen::Quaterniond::Identity();
};

struct FusionDiagnostics {
    long samples = 0;              // samples processed
    long rejected_samples = 0;     // non-finite, physically impossible or out-of-order samples skipped
    long implausible_samples = 0;  // of those, finite but beyond what a head and the sensors can do (kMaxGyroRadS ...)
    long mag_implausible = 0;      // mag readings beyond kMaxMagNorm (treated as absent)
    double dt_s = 0.0;             // s, the interval integrated for the last sample (gaps clamped to max_dt_s)
    long time_gaps = 0;            // dt above max_dt_s
    long accel_rejected = 0;       // accel samples kept out of the tilt average (norm or spike)
    long mag_rejected = 0;         // mag samples not used for yaw (disturbed, no reference, too vertical)
    long mag_absent = 0;           // samples without a mag reading (mag_valid false or non-finite)
    long mag_used = 0;             // mag samples that corrected yaw
    long mag_fields_accepted = 0;  // reference fields accepted (first one included)
    long mag_auto_fits = 0;        // 4-point hard-iron fits applied
    long mag_online_resets = 0;    // yaw reference restarts after a change of the on-line offset
    long mag_online_restarts = 0;  // on-line fit windows started afresh after half a window of misfit
    double mag_online_spread = 0.0;        // rotation spread of the on-line fit's window (0..1)
    double mag_online_residual_rel = 0.0;  // its RMS residual / field norm
    bool mag_online_usable = false;        // the last solve passed its tests
    bool at_rest = false;                  // rest detector output of the last sample
    bool mag_disturbed = false;            // last sample's field judged disturbed
    int reference_count = 0;               // magnetometer reference points stored
    double tilt_error_rad = 0.0;           // angle between the averaged accel and up, before this step's correction
    double tilt_correction_rad = 0.0;      // correction applied this step
    double yaw_error_rad = 0.0;            // heading error of the last mag sample used
    double yaw_correction_rad = 0.0;       // correction applied this step
    // The part of yaw_correction_rad that finds north (the 1/n start-up gain above alpha_2 after north was (re)taken):
    // a change of the heading origin, not a drift correction (DisplayOrientation keeps it off the display).
    double yaw_north_rad = 0.0;
    long reconnects = 0;       // gaps over max_dt_s handled as a reconnect
    bool reacquiring = false;  // this sample is in the re-acquisition after a gap (the display keeps its offset)
    Eigen::Vector3d bias_sd_rad_s = Eigen::Vector3d::Zero();  // sqrt of the bias covariance's diagonal, rad/s
};

// Physical limits of the input stage: a sample beyond them is rejected and counted, never integrated. A head turns at
// most about 40 rad/s (2300 deg/s, far above measured peaks of ~1000 deg/s) and the DK1's wire format carries at most
// +-104.8 rad/s and +-104.8 m/s^2; the magnetometer limit holds for any unit (the earth field is ~0.5 gauss, ~50 uT).
inline constexpr double kMaxGyroRadS = 200.0;
inline constexpr double kMaxAccelM_S2 = 2000.0;
inline constexpr double kMaxMagNorm = 1e5;

// What Fusion::update (and Tracker::addSample) did with a sample: used, or why it was skipped. A skipped sample
// changes nothing but the counters (FusionDiagnostics::rejected_samples, implausible_samples).
enum class SampleStatus {
    kUsed,           // integrated, with the corrections that were due
    kFirst,          // the first sample: starts the timeline and the orientation (nothing integrated yet)
    kGapReset,       // used after a gap over FusionParams::max_dt_s: the orientation was taken again (a reconnect)
    kNonFinite,      // skipped: time, gyro or accel not finite
    kTimeBackwards,  // skipped: earlier than the last used sample
    kDuplicateTime,  // skipped: the same time as the last used sample
    kImplausible,    // skipped: finite and in order, but beyond kMaxGyroRadS or kMaxAccelM_S2
};
// True for kUsed, kFirst and kGapReset: the filter's orientation and time are this sample's.
constexpr bool sampleUsed(SampleStatus s) {
    return s == SampleStatus::kUsed || s == SampleStatus::kFirst || s == SampleStatus::kGapReset;
}
const char* describe(SampleStatus s);

class Fusion {
public:
    explicit Fusion(const FusionParams& params = {});

    // Recomputes derived values (gyro calibration inverse); the filter state is kept.
    void setParams(const FusionParams& params);
    const FusionParams& params() const { return params_; }
    void reset();

    // Processes one sample. Non-finite, out-of-order or implausible samples are skipped and counted, never
    // integrated; a non-finite or invalid magnetometer reading only skips the yaw step. Returns what was done.
    SampleStatus update(const ImuSample& sample);

    // Sets the current heading to zero (keeps tilt); later yaw corrections keep the new heading.
    void recenterYaw();

    Eigen::Quaterniond worldFromImu() const { return state_.world_from_imu; }
    // Bias-corrected angular velocity of the last sample, imu frame, rad/s.
    Eigen::Vector3d angularVelocityImu() const { return omega_imu_; }
    double timeS() const { return state_.t_s; }
    bool initialized() const { return state_.initialized; }

    const FusionState& state() const { return state_; }
    void setState(const FusionState& state) { state_ = state; }
    const FusionDiagnostics& diagnostics() const { return diag_; }

private:
    void initialize(const ImuSample& s);
    void tiltStep(const Eigen::Vector3d& accel_imu, double dt);
    void restStep(const Eigen::Vector3d& gyro_cal_imu, const ImuSample& s, double dt);
    // The yaw step of one magnetometer reading (uses this sample's bias-corrected rate omega_imu_): calibration,
    // then the three parts below; a reading that any part refuses is counted in FusionDiagnostics::mag_rejected.
    void magStep(const ImuSample& s, double dt);
    // Disturbance rejection: the low-passed norm and dip (mag unit, rad) against the reference field, a new field
    // accepted once steady, the hysteresis after a disturbance; true when the reading may correct the heading.
    bool magFieldUsable(double norm, double dip_rad, double dt, bool per_sample);
    // The reference point near the current orientation (paper sec. 6), a new one stored where none is near (the
    // first one is magnetic north); null when none is near and the list is full.
    MagReference* magReferenceFor(const Eigen::Vector3d& m_world);
    // Heading correction, eqs. (11)-(12): the error against the reference, the 1/n start-up or alpha_2 gain, the
    // north booking, the yaw residual for the bias, and the turn of the world. m_static: the reading after the static
    // calibration only (the north sums' frame).
    void headingCorrectionStep(MagReference& ref, const Eigen::Vector3d& m_world, const Eigen::Vector3d& m_static,
                               double dt, bool per_sample);
    void restartMagField();  // learn the field's norm and dip again, fresh references
    void refindHeading();    // the 1/n gains again, from n = mag_reconverge_samples
    // Feeds the on-line hard-iron fit and returns the reading with its offset removed once applied.
    Eigen::Vector3d onlineHardIronStep(const Eigen::Vector3d& m, double dt);
    void rotateWorld(const Eigen::Quaterniond& corr_world);     // world frame turns: q and the accel average
    void rotateWorldYaw(const Eigen::Quaterniond& corr_world);  // the same for a rotation about world up only
    void flushBiasLpTurn();  // the yaw turns owed to the bias loop's low-passes (FusionState::bias_lp_turn_c)
    void updateCoefficients(double dt);
    void biasStep(double dt);            // the bias Kalman update from the residuals since the last one
    void reconnect(const ImuSample& s);  // a gap: take the orientation again
    void yawResidualStep(double err, const Eigen::Vector3d& up_row, double dt);  // one used mag reading
    void resetYawResidual();  // the heading's reference changed: a new anchor

    FusionParams params_;
    calibration::GyroCalibration gyro_cal_;
    calibration::FourPointCollector four_point_;
    FusionState state_;
    FusionDiagnostics diag_;
    Eigen::Vector3d omega_imu_ = Eigen::Vector3d::Zero();
    bool mag_soft_identity_ = true;  // params_.mag_calibration.soft_iron is exactly I (setParams)
    // Coefficients derived from params and dt (VQF's Coefficients), recomputed when dt or the params change.
    struct Coefficients {
        double dt = -1.0;                               // s, the sample interval they were computed for
        double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0;  // Butterworth low-pass of the accel average
        double k_rest_lp = 1.0;                         // first-order gains 1 - exp(-dt / tau)
        double k_mag_current = 1.0;
        double k_mag_ref = 1.0;
        double k_mag = 1.0;     // alpha_2 of eq. (12)
        double corr_dt = -1.0;  // s, the last accumulated yaw-step interval, and its gains
        double corr_k_mag_current = 1.0;
        double corr_k_mag_ref = 1.0;
        double alpha_tilt = 1.0;  // alpha of eq. (10)
        // From the params alone (no square roots or divisions per sample).
        double rest_gyro_threshold_sq = 0.0;   // (rad/s)^2
        double rest_accel_threshold_sq = 0.0;  // (m/s^2)^2
        double rest_mag_sin_sq = 0.0;          // sin^2 of rest_mag_threshold_rad (0: no mag test)
        double rest_bias_change_sq = 0.0;      // (rad/s)^2
        bool accel_spike_check = false;        // accel_reject_spike_m_s2 is finite
        double bias_dt = -1.0;                 // s, the bias update's interval the next three are for
        double bias_b0 = 1.0, bias_a1 = 0.0, bias_a2 = 0.0;
    };
    Coefficients coef_;
};

}  // namespace riftlab::tracker
