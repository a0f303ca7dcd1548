// Gyro calibration, paper eq. (4): measured = K * true + b(T), so true = K^-1 * (measured - b(T)), with the bias b
// read from a temperature table (linear interpolation) or a constant. Frame: imu. Units: rad/s, deg C.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace riftlab::tracker::calibration {

struct GyroBiasAtTemperature {
    double temperature_c = 25.0;                         // deg C
    Eigen::Vector3d bias_imu = Eigen::Vector3d::Zero();  // rad/s, zero-rate offset at that temperature
};

struct GyroCalibrationParams {
    Eigen::Matrix3d scale = Eigen::Matrix3d::Identity();  // K of eq. (4): scale and cross-axis terms
    Eigen::Vector3d bias_imu = Eigen::Vector3d::Zero();   // rad/s, b of eq. (4) when the table is empty or T unknown
    // Optional temperature-dependent bias table, any order (sorted by setParams). Between entries the bias is
    // interpolated linearly; outside it is held at the nearest entry (no extrapolation).
    std::vector<GyroBiasAtTemperature> bias_table;
};

class GyroCalibration {
public:
    explicit GyroCalibration(const GyroCalibrationParams& params = {});
    void setParams(const GyroCalibrationParams& params);  // sorts the table, inverts K (falls back to I if singular)
    const GyroCalibrationParams& params() const { return params_; }
    bool scaleInvertible() const { return scale_ok_; }

    // Bias at a temperature, rad/s; NaN temperature uses params().bias_imu.
    Eigen::Vector3d biasAt(double temperature_c) const;
    // Calibrated rate, imu frame, rad/s: K^-1 (measured - b(T)).
    Eigen::Vector3d apply(const Eigen::Vector3d& measured_imu, double temperature_c) const {
        if (identity_ && params_.bias_table.empty()) return measured_imu - params_.bias_imu;
        return scale_inv_ * (measured_imu - biasAt(temperature_c));
    }

private:
    GyroCalibrationParams params_;
    Eigen::Matrix3d scale_inv_ = Eigen::Matrix3d::Identity();
    bool identity_ = true;
    bool scale_ok_ = true;
};

}  // namespace riftlab::tracker::calibration
