#include "tracker/tracker.hpp"

#include <cmath>

#include "tracker/frames.hpp"
#include "tracker/math.hpp"

namespace riftlab::tracker {

Tracker::Tracker(const TrackerParams& params)
    : params_(params),
      fusion_(params.fusion),
      display_(params.display),
      history_(static_cast<std::size_t>(std::max(2, params.history_capacity))),
      predictor_(params.prediction),
      torso_(params.torso, params.neck) {}

Expected<void> Tracker::setParams(const TrackerParams& p) {
    Predictor trial;
    if (auto r = trial.setParams(p.prediction); !r) return r;
    const bool history_changed = p.history_capacity != params_.history_capacity;
    params_ = p;
    fusion_.setParams(p.fusion);
    display_.setParams(p.display);
    (void)predictor_.setParams(p.prediction);
    torso_.setParams(p.torso, p.neck);
    if (history_changed) history_ = PoseHistory(static_cast<std::size_t>(std::max(2, p.history_capacity)));
    return {};
}

void Tracker::reset() {
    fusion_.reset();
    display_.reset();
    history_.clear();
    predictor_.reset();
    torso_.reset();
    recenter_ = Eigen::Quaterniond::Identity();
    recentred_ = false;
    have_last_ = false;
}

SampleStatus Tracker::addSample(const ImuSample& s) {
    const SampleStatus status = fusion_.update(s);
    if (!sampleUsed(status)) return status;
    const FusionDiagnostics& fd = fusion_.diagnostics();
    display_.update(fd.dt_s, fusion_.angularVelocityImu(), fusion_.worldFromImu(), fd.yaw_north_rad, fd.reacquiring);
    const Eigen::Quaterniond world_from_head = display_.worldFromImu() * kHeadFromImu.conjugate();
    const Eigen::Vector3d omega_head = kHeadFromImu * fusion_.angularVelocityImu();
    const double t = fusion_.timeS();
    history_.push(PoseEntry{t, world_from_head, omega_head});
    predictor_.addSample(t, omega_head);
    if (params_.torso.enabled) {
        const double dt = have_last_ ? t - last_t_s_ : 0.0;
        torso_.update(dt, world_from_head, world_from_head * omega_head,
                      linearAccelerationWorld(display_.worldFromImu(), s.accel_imu, params_.torso.gravity_m_s2));
    }
    last_t_s_ = t;
    have_last_ = true;
    return status;
}

TrackerPrediction Tracker::predict(double target_t_s) const {
    TrackerPrediction r;
    r.target_t_s = target_t_s;
    if (history_.empty() || !std::isfinite(target_t_s)) return r;
    const PoseEntry& newest = history_.newest();
    r.horizon_s = target_t_s - newest.t_s;
    Eigen::Quaterniond q;
    if (r.horizon_s > 1e-9) {
        r.status = PoseStatus::kPredicted;
        r.horizon_used_s = predictor_.horizonUsedS(r.horizon_s);
        q = predictor_.predict(newest.world_from_head, r.horizon_s);
        r.omega_head = predictor_.omegaHead();
    } else {
        const PoseQuery h = history_.at(target_t_s);
        r.status = h.status;
        q = h.pose.world_from_head;
        r.omega_head = h.pose.omega_head;
    }
    r.world_from_head = (recenter_ * q).normalized();
    r.omega_world = r.world_from_head * r.omega_head;
    return r;
}

HeadPose Tracker::headPose(double target_t_s) const {
    HeadPose p;
    p.orientation = predict(target_t_s);
    const Eigen::Quaterniond& q = p.orientation.world_from_head;
    p.centre_eye_world =
        params_.torso.enabled ? Eigen::Vector3d(recenter_ * torso_.positionWorld()) : centreEyeWorld(q, params_.neck);
    p.eye_left_world = p.centre_eye_world + q * eyeInHead(Eye::kLeft, params_.neck);
    p.eye_right_world = p.centre_eye_world + q * eyeInHead(Eye::kRight, params_.neck);
    return p;
}

Eigen::Vector3d Tracker::eyePosition(Eye eye, double target_t_s) const {
    const HeadPose p = headPose(target_t_s);
    return eye == Eye::kLeft ? p.eye_left_world : p.eye_right_world;
}

void Tracker::recenter() {
    if (history_.empty()) return;
    // Heading of the forward axis (-Z) projected on the horizontal plane; rotate it back to -Z about +Y.
    const Eigen::Vector3d fwd = history_.newest().world_from_head * Eigen::Vector3d(0, 0, -1);
    if (std::hypot(fwd.x(), fwd.z()) < 1e-6) return;    // looking straight up or down: heading undefined
    const double yaw = std::atan2(-fwd.x(), -fwd.z());  // 0 when looking along -Z, positive toward -X (left)
    recenter_ = quatFromAxisAngle(kUpWorld, -yaw);
    recentred_ = true;
}

Eigen::Quaterniond Tracker::absoluteWorldFromHead() const { return fusion_.worldFromImu() * kHeadFromImu.conjugate(); }

Eigen::Quaterniond Tracker::displayWorldFromHead() const { return display_.worldFromImu() * kHeadFromImu.conjugate(); }

TrackerDiagnostics Tracker::diagnostics() const {
    TrackerDiagnostics d;
    d.fusion = fusion_.diagnostics();
    d.predictor = predictor_.diagnostics();
    d.history_rejected = history_.rejectedCount();
    d.history_size = history_.size();
    d.newest_t_s = history_.empty() ? 0.0 : history_.newest().t_s;
    d.speed_rad_s = predictor_.omegaHead().norm();
    d.recentred = recentred_;
    d.display_pending_error_rad = display_.pendingErrorRad();
    const double dt = d.fusion.dt_s;
    d.display_correction_rad_s = dt > 0.0 ? display_.lastCorrectionRad() / dt : 0.0;
    d.display_bound_rad_s = display_.lastBoundRadS();
    d.display_heading_offset_rad = display_.headingOffsetRad();
    return d;
}

}  // namespace riftlab::tracker
