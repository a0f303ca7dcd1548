#include "tracker/calibration/gyro_calibration.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace riftlab::tracker::calibration {

GyroCalibration::GyroCalibration(const GyroCalibrationParams& params) { setParams(params); }

void GyroCalibration::setParams(const GyroCalibrationParams& params) {
    params_ = params;
    std::erase_if(params_.bias_table, [](const GyroBiasAtTemperature& e) {
        return !std::isfinite(e.temperature_c) || !e.bias_imu.allFinite();
    });
    std::sort(params_.bias_table.begin(), params_.bias_table.end(),
              [](const auto& a, const auto& b) { return a.temperature_c < b.temperature_c; });
    if (!params_.bias_imu.allFinite()) params_.bias_imu.setZero();
    const double det = params_.scale.allFinite() ? params_.scale.determinant() : 0.0;
    scale_ok_ = std::abs(det) > 1e-6;
    scale_inv_ = scale_ok_ ? Eigen::Matrix3d(params_.scale.inverse()) : Eigen::Matrix3d::Identity();
    identity_ = scale_inv_.isIdentity(0.0);
}

Eigen::Vector3d GyroCalibration::biasAt(double temperature_c) const {
    const auto& t = params_.bias_table;
    if (t.empty() || !std::isfinite(temperature_c)) return params_.bias_imu;
    if (temperature_c <= t.front().temperature_c) return t.front().bias_imu;
    if (temperature_c >= t.back().temperature_c) return t.back().bias_imu;
    const auto hi = std::upper_bound(t.begin(), t.end(), temperature_c,
                                     [](double x, const GyroBiasAtTemperature& e) { return x < e.temperature_c; });
    const auto lo = hi - 1;
    const double span = hi->temperature_c - lo->temperature_c;
    const double w = span > 0.0 ? (temperature_c - lo->temperature_c) / span : 0.0;
    return (1.0 - w) * lo->bias_imu + w * hi->bias_imu;
}

}  // namespace riftlab::tracker::calibration
