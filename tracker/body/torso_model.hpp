// Position from the IMU alone (paper sec. 8): the seated two-link model of eqs. (14)-(16), and plain double
// integration of the gravity-free acceleration as the baseline (Fig. 11). Frames: world (+Y up); head and torso
// orientations world_from_head, world_from_torso; angular velocities in the world frame. Units: m, m/s, m/s^2, s.
#pragma once

#include <Eigen/Geometry>

#include "tracker/body/neck_model.hpp"

namespace riftlab::tracker {

// Measured linear acceleration in the world frame: R * accel_imu - g * up (accel_imu is specific force).
Eigen::Vector3d linearAccelerationWorld(const Eigen::Quaterniond& world_from_imu, const Eigen::Vector3d& accel_imu,
                                        double gravity_m_s2);

// Eq. (15) as A * omega1 = b with A = -hat(r1) (rank 2: rotation about r1 moves nothing). b is projected onto the
// span of A (the plane orthogonal to r1), b_A, and the minimum-norm solution omega1 = r1 x b_A / |r1|^2 returned.
struct TorsoRateSolution {
    Eigen::Vector3d omega_torso_world = Eigen::Vector3d::Zero();  // rad/s
    Eigen::Vector3d b_projected = Eigen::Vector3d::Zero();        // m/s, b_A
};
TorsoRateSolution solveTorsoRate(const Eigen::Vector3d& r1_world, const Eigen::Vector3d& b_world);

struct TorsoParams {
    bool enabled = false;               // Tracker: use the torso model (true) or the neck model only for position
    double torso_length_m = 0.55;       // m, seat to neck pivot (l_t of eq. 14)
    double gravity_m_s2 = 9.80665;      // m/s^2, subtracted from the world-frame accelerometer
    double upright_gain_1_s = 0.05;     // 1/s, pulls the torso estimate back to upright (0 = paper)
    double velocity_damping_1_s = 0.5;  // 1/s, leak of the integrated head velocity (0 = paper)
    double max_lean_rad = 1.0;          // rad, torso tilt from vertical is clamped to this
};

struct TorsoState {
    Eigen::Quaterniond world_from_torso = Eigen::Quaterniond::Identity();
    Eigen::Vector3d head_velocity_world = Eigen::Vector3d::Zero();  // m/s, v_1 of eqs. (15)-(16)
    Eigen::Vector3d omega_torso_world = Eigen::Vector3d::Zero();    // rad/s, last solution of eq. (15)
    Eigen::Vector3d rest_eye_world = Eigen::Vector3d::Zero();       // m, r1 + r at the first update
    bool initialized = false;
};

class TorsoModel {
public:
    explicit TorsoModel(const TorsoParams& torso = {}, const NeckModelParams& neck = {});
    void setParams(const TorsoParams& torso, const NeckModelParams& neck);
    void reset();

    // One step: world_from_head from the filter, omega_head_world its angular velocity, accel_linear_world the
    // gravity-free acceleration, dt_s > 0 (ignored otherwise). The first call only sets the rest pose.
    void update(double dt_s, const Eigen::Quaterniond& world_from_head, const Eigen::Vector3d& omega_head_world,
                const Eigen::Vector3d& accel_linear_world);

    // Centre-eye position relative to where it was at the first update, m (eq. 14 minus its start value).
    Eigen::Vector3d positionWorld() const { return position_; }
    const TorsoState& state() const { return state_; }

private:
    TorsoParams torso_;
    NeckModelParams neck_;
    TorsoState state_;
    Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
};

// Baseline: v += a dt, p += v dt (semi-implicit Euler) of the gravity-free acceleration.
class DoubleIntegrator {
public:
    void reset() {
        velocity_.setZero();
        position_.setZero();
    }
    void update(double dt_s, const Eigen::Vector3d& accel_linear_world);
    Eigen::Vector3d positionWorld() const { return position_; }
    Eigen::Vector3d velocityWorld() const { return velocity_; }

private:
    Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
};

}  // namespace riftlab::tracker
