#include "tracker/fusion/display_orientation.hpp"

#include <algorithm>
#include <cmath>

#include "tracker/frames.hpp"
#include "tracker/math.hpp"
#include "tracker/units.hpp"

namespace riftlab::tracker {

void DisplayOrientation::reset() {
    world_from_imu_ = Eigen::Quaterniond::Identity();
    heading_offset_rad_ = 0.0;
    run_time_s_ = 0.0;
    pending_error_rad_ = 0.0;
    last_correction_rad_ = 0.0;
    last_bound_rad_s_ = 0.0;
    initialized_ = false;
    last_target_ = Eigen::Quaterniond::Identity();
    reacquire_offset_ = Eigen::Quaterniond::Identity();
    reacquiring_ = false;
}

double DisplayOrientation::boundRadS(const DisplayParams& p, double speed_rad_s) {
    const double still = std::max(0.0, p.correction_still_deg_s) * kDegToRad;
    const double cap = std::max(0.0, p.correction_max_deg_s) * kDegToRad;
    const double speed = std::isfinite(speed_rad_s) ? std::abs(speed_rad_s) : 0.0;
    return std::min(cap, still + std::max(0.0, p.correction_speed_fraction) * speed);
}

double DisplayOrientation::correctionBoundRadS(const DisplayParams& p, double speed_rad_s) {
    const double speed = std::isfinite(speed_rad_s) ? std::abs(speed_rad_s) : 0.0;
    return std::max(0.0, boundRadS(p, speed) - std::max(0.0, p.correction_gyro_margin) * speed);
}

Eigen::Quaterniond DisplayOrientation::targetWorldFromImu(const Eigen::Quaterniond& filter_world_from_imu) const {
    return quatFromAxisAngle(kUpWorld, heading_offset_rad_) * filter_world_from_imu;
}

void DisplayOrientation::update(double dt, const Eigen::Vector3d& omega_imu, const Eigen::Quaterniond& filter_q,
                                double yaw_north_rad, bool reacquiring) {
    last_correction_rad_ = 0.0;
    last_bound_rad_s_ = correctionBoundRadS(params_, omega_imu.norm());
    // Finding north turns the filter's world about up; the display's heading origin takes the turn instead.
    if (std::isfinite(yaw_north_rad))
        heading_offset_rad_ = std::remainder(heading_offset_rad_ - yaw_north_rad, 2.0 * kPi);
    const Eigen::Quaterniond target = targetWorldFromImu(filter_q);
    const Eigen::Quaterniond previous_target = last_target_;
    last_target_ = target;
    if (initialized_ && reacquiring) {
        if (!reacquiring_) reacquire_offset_ = (world_from_imu_ * previous_target.conjugate()).normalized();
        reacquiring_ = true;
        world_from_imu_ = (reacquire_offset_ * target).normalized();
        pending_error_rad_ = rotationAngle(reacquire_offset_);
        return;
    }
    reacquiring_ = false;
    if (!initialized_ || run_time_s_ < params_.settle_s) {
        // Before the first frames: the filter's levelled start-up, followed exactly.
        if (initialized_) run_time_s_ += dt;
        world_from_imu_ = target.normalized();
        initialized_ = true;
        pending_error_rad_ = 0.0;
        return;
    }
    run_time_s_ += dt;
    // The gyro integration (the same rate and interval the filter integrated).
    const Eigen::Quaterniond integrated = (world_from_imu_ * quatFromRotationVector(omega_imu * dt)).normalized();
    // The remaining correction, in the world frame, and at most bound * dt of it.
    const Eigen::Quaterniond e = canonical(target * integrated.conjugate());
    const double s = e.vec().norm();
    const double angle = rotationAngle(e);
    const double max_step = last_bound_rad_s_ * dt;
    if (angle <= max_step || !(s > 0.0)) {
        world_from_imu_ = target.normalized();
        last_correction_rad_ = angle;
        pending_error_rad_ = 0.0;
        return;
    }
    const Eigen::Vector3d axis = e.vec() / s;
    world_from_imu_ = (quatFromAxisAngle(axis, max_step) * integrated).normalized();
    last_correction_rad_ = max_step;
    pending_error_rad_ = angle - max_step;
}

}  // namespace riftlab::tracker
