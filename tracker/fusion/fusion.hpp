// Orientation filter of the paper (secs. 3-6): gyro integration on unit quaternions, tilt correction from gravity,
// yaw correction from the magnetometer. Frames: world_from_imu (frames.hpp). Units: SI, angles in rad.
#pragma once

#include <Eigen/Geometry>

#include "tracker/imu_sample.hpp"

namespace riftlab::tracker {

struct FusionParams {
    bool mag_enabled = true;  // use the magnetometer for yaw correction
};

struct FusionState {
    Eigen::Quaterniond world_from_imu = Eigen::Quaterniond::Identity();
    Eigen::Vector3d gyro_bias_imu = Eigen::Vector3d::Zero();  // rad/s
    double t_s = 0.0;     // time of the last sample, s
    bool initialized = false;
};

struct FusionDiagnostics {
    long samples = 0;           // samples processed
    long rejected_samples = 0;  // non-finite or out-of-order samples skipped
};

class Fusion {
public:
    explicit Fusion(const FusionParams& params = {});

    void setParams(const FusionParams& params);
    const FusionParams& params() const { return params_; }
    void reset();

    // Processes one sample. Non-finite or out-of-order samples are skipped and counted, never integrated.
    void update(const ImuSample& sample);

    Eigen::Quaterniond worldFromImu() const { return state_.world_from_imu; }
    // Bias-corrected angular velocity of the last sample, imu frame, rad/s.
    Eigen::Vector3d angularVelocityImu() const { return omega_imu_; }
    double timeS() const { return state_.t_s; }
    bool initialized() const { return state_.initialized; }

    const FusionState& state() const { return state_; }
    void setState(const FusionState& state) { state_ = state; }
    const FusionDiagnostics& diagnostics() const { return diag_; }

private:
    FusionParams params_;
    FusionState state_;
    FusionDiagnostics diag_;
    Eigen::Vector3d omega_imu_ = Eigen::Vector3d::Zero();
};

}  // namespace riftlab::tracker
