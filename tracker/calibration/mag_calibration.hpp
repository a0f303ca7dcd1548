// Magnetometer calibration: an affine hard + soft iron correction m_cal = soft_iron * (m_raw - hard_iron), the
// least-squares ellipsoid fit that finds it from many samples, and the SDK's 4-point sphere fit (hard iron only)
// with its automatic point collection. Frame: imu. Units: the magnetometer's own (gauss, uT): every threshold is
// relative to the field norm, so the same code works for both. Calibration values are never assumed exact.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "base/expected.hpp"

namespace riftlab::tracker::calibration {

struct MagCalibration {
    Eigen::Vector3d hard_iron = Eigen::Vector3d::Zero();      // mag unit, offset subtracted first
    Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();  // unitless, applied after the offset
    Eigen::Vector3d apply(const Eigen::Vector3d& raw_imu) const { return soft_iron * (raw_imu - hard_iron); }
};

struct EllipsoidFitResult {
    MagCalibration calibration;     // maps the samples onto a sphere of radius `radius`
    double radius = 0.0;            // mag unit: geometric mean radius of the fitted ellipsoid
    double rms_residual_rel = 0.0;  // RMS of (|m_cal| / radius - 1) over the samples
};

// Least-squares fit of a general ellipsoid (9 parameters) to the samples; the soft-iron matrix is the symmetric
// square root of the ellipsoid's shape, scaled to keep the mean radius. Needs at least 9 finite samples spread in
// all directions: fails with kInvalidArgument otherwise (too few, degenerate, or not an ellipsoid).
Expected<EllipsoidFitResult> fitEllipsoid(const std::vector<Eigen::Vector3d>& samples_imu);

// Centre of the sphere through four points (the SDK's hard-iron fit); nullopt when they are (nearly) coplanar.
std::optional<Eigen::Vector3d> sphereCenterFrom4(const std::array<Eigen::Vector3d, 4>& points);

struct FourPointParams {
    double min_angle_rad = 0.5;  // rad, each point's orientation differs from all earlier ones (SDK 0.5)
    // Each point's mag differs from all earlier ones by this fraction of the field norm (SDK: 0.2 gauss for a
    // ~0.5 gauss field, so 0.4), and the 4th lies this far off the plane of the first three.
    double min_separation_rel = 0.4;
    double max_radius_change_rel = 0.5;  // a fit whose radius differs from the mean raw norm by more is refused
};

// Collects the 4 points automatically while the headset is used: add() every (orientation, raw mag) sample; once
// four well-separated points are in, result() holds the fitted hard iron and the collector starts over.
class FourPointCollector {
public:
    explicit FourPointCollector(const FourPointParams& params = {}) : params_(params) {}
    // Returns true when this sample completed a fit (result() updated).
    bool add(const Eigen::Quaterniond& world_from_imu, const Eigen::Vector3d& raw_mag_imu);
    const std::optional<Eigen::Vector3d>& result() const { return result_; }
    int pointCount() const { return count_; }
    int fitsDone() const { return fits_; }
    void reset() { count_ = 0; }

private:
    FourPointParams params_;
    std::array<Eigen::Quaterniond, 4> q_{};
    std::array<Eigen::Vector3d, 4> m_{};
    int count_ = 0;
    int fits_ = 0;
    std::optional<Eigen::Vector3d> result_;
};

}  // namespace riftlab::tracker::calibration
