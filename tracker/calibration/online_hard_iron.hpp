// On-line hard-iron estimate from the tracked orientation: the earth field m_world is constant, so every calibrated
// reading is y = R^T m_world + b with R = world_from_imu and b the remaining sensor-frame offset. Over a window
// (exponential forgetting) the six unknowns (m_world, b) are a linear least-squares problem whose normal equations
// only need four running sums (sum w, sum w R, sum w R y, sum w y), so adding a reading costs a few dozen flops.
// Only rotation separates b from the earth field: with the head turning about one axis the offset along that axis
// is not observable and stays at its prior (a small ridge), which is harmless (an offset along the turning axis,
// e.g. vertical for yaw, does not change the heading). The estimate is offered only when the rotations spread over
// at least two axes and the readings fit the model (small residual): a field that changes with place (a magnet in
// the room) fits badly and is not taken for a calibration. Frame: imu; units: the magnetometer's.
#pragma once

#include <Eigen/Geometry>

namespace riftlab::tracker::calibration {

struct OnlineHardIronParams {
    double tau_s = 60.0;       // s, forgetting time of the sums (the window)
    double min_time_s = 10.0;  // s of readings before an estimate is offered
    double min_spread = 0.3;   // rotation spread: 2nd eigenvalue of the offset's information / weight
    // A smaller spread is enough when the applied offset plainly does not explain the readings (its residual above
    // max_residual_rel and over twice the fit's: an uncalibrated sensor) and the fit does: turns of about +-15 deg
    // about one axis observe the offset across that axis, the part that moves the heading.
    double min_spread_misfit = 0.02;
    double max_residual_rel = 0.04;  // RMS model residual / |m_world| above which no estimate is offered
    double ridge = 1e-3;             // pull towards the prior in unobservable directions (fraction of the weight)
};

struct OnlineHardIronState {
    double weight = 0.0;                                        // sum w
    double time_s = 0.0;                                        // s of readings added
    Eigen::Matrix3d sum_r = Eigen::Matrix3d::Zero();            // sum w R
    Eigen::Vector3d sum_ry = Eigen::Vector3d::Zero();           // sum w R y (world frame)
    Eigen::Vector3d sum_y = Eigen::Vector3d::Zero();            // sum w y (imu frame)
    double sum_yy = 0.0;                                        // sum w |y|^2
    double last_dt = -1.0, last_tau_s = -1.0, last_keep = 0.0;  // exp(-dt / tau_s) cached for the last dt, tau
};

struct OnlineHardIronEstimate {
    Eigen::Vector3d hard_iron_imu = Eigen::Vector3d::Zero();  // b, mag unit: subtract from the readings
    Eigen::Vector3d field_world = Eigen::Vector3d::Zero();    // m_world, mag unit
    double spread = 0.0;              // 2nd eigenvalue of the offset's normalised information (0: no rotation, 1: all)
    double residual_rel = 0.0;        // RMS residual of the fit / |m_world|
    double prior_residual_rel = 0.0;  // the same with the offset held at the prior (the applied one)
    bool usable = false;              // enough time, spread and a small residual
};

// Adds one reading y (imu frame, after the static calibration) at orientation world_from_imu, covering dt seconds.
void addOnlineHardIron(OnlineHardIronState& state, const OnlineHardIronParams& params,
                       const Eigen::Quaterniond& world_from_imu, const Eigen::Vector3d& y_imu, double dt);

// Solves the window's least squares, pulled towards `prior` where the rotations do not observe the offset.
OnlineHardIronEstimate solveOnlineHardIron(const OnlineHardIronState& state, const OnlineHardIronParams& params,
                                           const Eigen::Vector3d& prior);

}  // namespace riftlab::tracker::calibration
