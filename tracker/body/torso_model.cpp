#include "tracker/body/torso_model.hpp"

#include <algorithm>
#include <cmath>

#include "tracker/frames.hpp"
#include "tracker/math.hpp"

namespace riftlab::tracker {

Eigen::Vector3d linearAccelerationWorld(const Eigen::Quaterniond& world_from_imu, const Eigen::Vector3d& accel_imu,
                                        double gravity_m_s2) {
    return world_from_imu * accel_imu - gravity_m_s2 * kUpWorld;
}

TorsoRateSolution solveTorsoRate(const Eigen::Vector3d& r1, const Eigen::Vector3d& b) {
    TorsoRateSolution s;
    const double n2 = r1.squaredNorm();
    if (!(n2 > 0.0)) return s;
    s.b_projected = b - r1 * (r1.dot(b) / n2);
    s.omega_torso_world = r1.cross(s.b_projected) / n2;
    return s;
}

TorsoModel::TorsoModel(const TorsoParams& torso, const NeckModelParams& neck) : torso_(torso), neck_(neck) {}

void TorsoModel::setParams(const TorsoParams& torso, const NeckModelParams& neck) {
    torso_ = torso;
    neck_ = neck;
}

void TorsoModel::reset() {
    state_ = TorsoState{};
    position_.setZero();
}

void TorsoModel::update(double dt, const Eigen::Quaterniond& world_from_head, const Eigen::Vector3d& omega_head_world,
                        const Eigen::Vector3d& accel_linear_world) {
    const Eigen::Vector3d up_torso(0.0, torso_.torso_length_m, 0.0);
    const Eigen::Vector3d neck = neckToEyeHead(neck_);
    if (!state_.initialized) {
        state_.rest_eye_world = state_.world_from_torso * up_torso + world_from_head * neck;
        state_.initialized = true;
        return;
    }
    if (!(dt > 0.0) || !accel_linear_world.allFinite() || !omega_head_world.allFinite()) return;

    // Integrate the measured acceleration, then project the velocity onto what the two links can do.
    const Eigen::Vector3d v_pred =
        state_.head_velocity_world * std::exp(-torso_.velocity_damping_1_s * dt) + accel_linear_world * dt;
    const Eigen::Vector3d r1 = state_.world_from_torso * up_torso;  // eq. (14), first term
    const Eigen::Vector3d r = world_from_head * neck;               // eq. (14), second term
    const Eigen::Vector3d b = v_pred - omega_head_world.cross(r);   // eq. (15): omega1 x r1 = v1 - omega x r
    TorsoRateSolution sol = solveTorsoRate(r1, b);
    // Optional pull back to upright (a weak prior: a seated torso leans and returns).
    Eigen::Vector3d omega1 = sol.omega_torso_world;
    if (torso_.upright_gain_1_s > 0.0) {
        const Eigen::Vector3d tilt = rotationVectorFromQuat(state_.world_from_torso);
        omega1 -= torso_.upright_gain_1_s * (tilt - tilt.dot(kUpWorld) * kUpWorld);
    }
    state_.omega_torso_world = omega1;
    state_.head_velocity_world = sol.b_projected + omega_head_world.cross(r);  // eq. (16)

    // Torso orientation: world-frame rate, so the step multiplies from the left (paper footnote 2).
    Eigen::Quaterniond q1 = (quatFromRotationVector(omega1 * dt) * state_.world_from_torso).normalized();
    const Eigen::Vector3d axis = q1 * Eigen::Vector3d::UnitY();
    const double lean = std::acos(std::clamp(axis.dot(kUpWorld), -1.0, 1.0));
    if (lean > torso_.max_lean_rad) {
        // Rotate the torso back onto the cone of the allowed lean, about the horizontal axis of the excess.
        const Eigen::Vector3d h = kUpWorld.cross(axis);
        if (h.norm() > 1e-12) q1 = (quatFromAxisAngle(h.normalized(), torso_.max_lean_rad - lean) * q1).normalized();
    }
    state_.world_from_torso = q1;
    position_ = q1 * up_torso + r - state_.rest_eye_world;
}

void DoubleIntegrator::update(double dt, const Eigen::Vector3d& a) {
    if (!(dt > 0.0) || !a.allFinite()) return;
    velocity_ += a * dt;
    position_ += velocity_ * dt;
}

}  // namespace riftlab::tracker
