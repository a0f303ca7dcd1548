// The tracker facade the renderer and the app use: the orientation filter (Fusion), a pose history, the predictor,
// and the neck / torso models for the eye positions. Feed samples with addSample(); ask for the pose at the time
// the photons will be seen with predict(target_t_s) / headPose(). Frames: world_from_head (frames.hpp), eye
// positions in world, m. Time: the samples' t_s (device timeline), s. Pure and deterministic; not thread-safe
// (one thread feeds and queries, as the render loop does).
#pragma once

#include <Eigen/Geometry>

#include "base/expected.hpp"
#include "tracker/body/neck_model.hpp"
#include "tracker/body/torso_model.hpp"
#include "tracker/fusion/display_orientation.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/imu_sample.hpp"
#include "tracker/predict/pose_history.hpp"
#include "tracker/predict/predictor.hpp"

namespace riftlab::tracker {

struct TrackerParams {
    FusionParams fusion;          // orientation filter (the absolute, north-referenced estimate)
    DisplayParams display;        // the shown orientation: imperceptible corrections of the filter's estimate
    PredictionParams prediction;  // predictor and horizon schedule
    NeckModelParams neck;         // eye positions from the orientation (eq. 13)
    TorsoParams torso;            // seated two-link model (eqs. 14-16), when enabled
    int history_capacity = 4096;  // poses kept for "orientation at t" queries (about 4 s at 1 kHz)
};

struct TrackerPrediction {
    PoseStatus status = PoseStatus::kInvalid;  // predicted / interpolated / exact / before-start / invalid
    double target_t_s = 0.0;                   // s, the time asked for
    double horizon_s = 0.0;                    // s, target minus the newest sample time (negative: in the past)
    double horizon_used_s = 0.0;               // s, horizon the predictor applied after clamping and shortening
    Eigen::Quaterniond world_from_head = Eigen::Quaterniond::Identity();  // recentred
    Eigen::Vector3d omega_head = Eigen::Vector3d::Zero();                 // rad/s, smoothed, head frame
    Eigen::Vector3d omega_world = Eigen::Vector3d::Zero();  // rad/s, the same in the (recentred) world frame
};

struct HeadPose {
    TrackerPrediction orientation;
    Eigen::Vector3d centre_eye_world = Eigen::Vector3d::Zero();  // m, relative to the rest / start position
    Eigen::Vector3d eye_left_world = Eigen::Vector3d::Zero();    // m
    Eigen::Vector3d eye_right_world = Eigen::Vector3d::Zero();   // m
};

struct TrackerDiagnostics {
    FusionDiagnostics fusion;
    PredictorDiagnostics predictor;
    long history_rejected = 0;  // poses the history refused (time not increasing)
    std::size_t history_size = 0;
    double newest_t_s = 0.0;   // s, time of the newest sample
    double speed_rad_s = 0.0;  // |omega| used by the predictor
    bool recentred = false;
    double display_pending_error_rad = 0.0;   // angle between the display and the filter still to be corrected
    double display_correction_rad_s = 0.0;    // correction speed applied to the display by the last sample
    double display_bound_rad_s = 0.0;         // its bound at that sample
    double display_heading_offset_rad = 0.0;  // heading of the display's world in the filter's (north found)
};

class Tracker {
public:
    explicit Tracker(const TrackerParams& params = {});
    // Applies new parameters (the tuning UI edits a copy). The filter state is kept; the predictor and history
    // restart when their settings change. Error (kInvalidArgument) for impossible prediction settings; the old
    // parameters stay then.
    Expected<void> setParams(const TrackerParams& params);
    const TrackerParams& params() const { return params_; }
    void reset();

    // One IMU sample (imu frame, SI). Returns the filter's status (Fusion::update): a skipped sample (non-finite,
    // out of order, implausible) changes nothing but the filter's counters.
    SampleStatus addSample(const ImuSample& sample);

    // Orientation at an absolute time: past the newest sample it is predicted; inside the history interpolated.
    TrackerPrediction predict(double target_t_s) const;
    // Orientation plus the centre-eye and eye positions (torso model when enabled, else neck model).
    HeadPose headPose(double target_t_s) const;
    Eigen::Vector3d eyePosition(Eye eye, double target_t_s) const;

    // Makes the current heading the forward direction (-Z): removes the yaw of the newest orientation, keeps tilt.
    void recenter();

    // The filter's absolute estimate of the newest sample (world: -Z magnetic north once the magnetometer has found
    // it), for evaluation against ground truth; not recentred. The pose history, predict() and headPose() use the
    // display orientation (DisplayOrientation), which never jumps.
    Eigen::Quaterniond absoluteWorldFromHead() const;
    // The display orientation of the newest sample (before prediction, not recentred).
    Eigen::Quaterniond displayWorldFromHead() const;
    const DisplayOrientation& display() const { return display_; }

    TrackerDiagnostics diagnostics() const;
    const Fusion& fusion() const { return fusion_; }
    const PoseHistory& history() const { return history_; }
    const Predictor& predictor() const { return predictor_; }
    const TorsoModel& torso() const { return torso_; }

private:
    TrackerParams params_;
    Fusion fusion_;
    DisplayOrientation display_;
    PoseHistory history_;
    Predictor predictor_;
    TorsoModel torso_;
    Eigen::Quaterniond recenter_ = Eigen::Quaterniond::Identity();  // world' from world
    bool recentred_ = false;
    double last_t_s_ = 0.0;
    bool have_last_ = false;
};

}  // namespace riftlab::tracker
