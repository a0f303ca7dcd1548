// The orientation the wearer sees (docs/orientation.md, "Two orientations"): the gyro integration of the filter's
// bias-corrected rate, pulled towards the filter's absolute estimate no faster than people perceive. The absolute
// estimate (Fusion) may jump (magnetic north found, a hard-iron re-fit, a tilt start-up); the display never does:
//  - its heading starts where the user faces: finding north (the filter's 1/n start-up gains after north is (re)taken,
//    FusionDiagnostics::yaw_north_rad) moves the heading origin, not the view;
//  - it is levelled before it is first shown (it follows the filter exactly during the first settle_s);
//  - every other correction (tilt, yaw drift, hard-iron re-fits, new references) turns it at most at
//    min(correction_max_deg_s, correction_still_deg_s + correction_speed_fraction * |omega|) less
//    correction_gyro_margin * |omega|, the angle between it and the absolute estimate (with the heading origin)
//    closing over seconds of head motion.
// Frames: world_from_imu (frames.hpp); the world of the display differs from the filter's by a rotation about up
// (headingOffsetRad). Units: s, rad, rad/s. Pure and deterministic.
#pragma once

#include <Eigen/Geometry>

namespace riftlab::tracker {

struct DisplayParams {
    // Bound on the rotation applied to the display beyond the gyro integration, deg/s: the base while the head is
    // still, plus a fraction of the head's angular speed while it turns, capped (scene-motion thresholds during head
    // yaw: docs/orientation.md).
    double correction_still_deg_s = 0.5;
    double correction_speed_fraction = 0.05;
    double correction_max_deg_s = 3.0;
    // The share of the head's angular speed the limiter leaves unused (fraction): the display integrates the gyro,
    // whose residual scale and cross-axis error turns the shown world by about that share of the speed by itself,
    // so corrections use at most bound - correction_gyro_margin * |omega| and the two together stay within the
    // bound (docs/orientation.md, "Two orientations").
    double correction_gyro_margin = 0.003;
    double settle_s = 0.05;  // s after the first sample during which the display follows the filter exactly. 0.05
};

class DisplayOrientation {
public:
    explicit DisplayOrientation(const DisplayParams& params = {}) : params_(params) {}
    void setParams(const DisplayParams& params) { params_ = params; }
    const DisplayParams& params() const { return params_; }
    void reset();

    // One filter step: dt_s the interval the filter integrated, omega_imu its bias-corrected rate (rad/s),
    // world_from_imu its estimate after this step's corrections, yaw_north_rad the part of this step's yaw correction
    // that found north (moved into the heading origin, never shown).
    // reacquiring: the filter takes its orientation again after a gap in the samples (FusionDiagnostics::reacquiring):
    // the head turned unseen, so the display follows the filter's new estimate keeping the offset it had to it before
    // the gap (what the wearer saw stays put); the offset is corrected through the bound as usual afterwards.
    void update(double dt_s, const Eigen::Vector3d& omega_imu, const Eigen::Quaterniond& world_from_imu,
                double yaw_north_rad, bool reacquiring = false);

    // The display orientation (display world from imu).
    const Eigen::Quaterniond& worldFromImu() const { return world_from_imu_; }
    // The filter's estimate in the display's world: where the display converges to.
    Eigen::Quaterniond targetWorldFromImu(const Eigen::Quaterniond& filter_world_from_imu) const;
    // Heading of the display's world relative to the filter's (rad about up).
    double headingOffsetRad() const { return heading_offset_rad_; }
    // Angle between the display and its target after the last update, rad (what is still to be corrected).
    double pendingErrorRad() const { return pending_error_rad_; }
    // Rotation applied to the display beyond the gyro integration in the last update, rad, and its bound
    // (correctionBoundRadS), rad/s.
    double lastCorrectionRad() const { return last_correction_rad_; }
    double lastBoundRadS() const { return last_bound_rad_s_; }
    bool initialized() const { return initialized_; }

    // The perception bound for a head turning at speed_rad_s, rad/s: how fast the shown world may turn against the
    // real one (what eval stability judges by).
    static double boundRadS(const DisplayParams& p, double speed_rad_s);
    // What the limiter applies, rad/s: the bound less correction_gyro_margin * speed (at least 0).
    static double correctionBoundRadS(const DisplayParams& p, double speed_rad_s);

private:
    DisplayParams params_;
    Eigen::Quaterniond world_from_imu_ = Eigen::Quaterniond::Identity();
    double heading_offset_rad_ = 0.0;
    double run_time_s_ = 0.0;
    double pending_error_rad_ = 0.0;
    double last_correction_rad_ = 0.0;
    double last_bound_rad_s_ = 0.0;
    bool initialized_ = false;
    Eigen::Quaterniond last_target_ = Eigen::Quaterniond::Identity();
    Eigen::Quaterniond reacquire_offset_ = Eigen::Quaterniond::Identity();  // display from target during a gap's
    bool reacquiring_ = false;                                              // re-acquisition
};

}  // namespace riftlab::tracker
