// Test helper: noise-free IMU samples of a known trajectory q(t) = world_from_imu. The gyro of each sample is the
// constant body rate that turns q(t - dt) into q(t) exactly, so gyro-only integration reproduces q(t).
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "tracker/frames.hpp"
#include "tracker/imu_sample.hpp"
#include "tracker/math.hpp"
#include "tracker/units.hpp"

namespace riftlab::test {

struct SimImu {
    std::function<Eigen::Quaterniond(double)> world_from_imu;
    Eigen::Vector3d field_world = Eigen::Vector3d(0.0, -0.4, -0.2);  // gauss: north (-Z) and down (dip ~63 deg)
    Eigen::Vector3d gyro_bias_imu = Eigen::Vector3d::Zero();
    double period_s = 1e-3;

    tracker::ImuSample sample(long i) const {
        const double t = static_cast<double>(i) * period_s;
        const Eigen::Quaterniond q = world_from_imu(t);
        const Eigen::Quaterniond q_prev = world_from_imu(t - period_s);
        tracker::ImuSample s;
        s.t_s = t;
        s.gyro_imu = tracker::rotationVectorFromQuat(q_prev.conjugate() * q) / period_s + gyro_bias_imu;
        s.accel_imu = q.conjugate() * (kStandardGravity * tracker::kUpWorld);
        s.mag_imu = q.conjugate() * field_world;
        s.temperature_c = 25.0;
        return s;
    }
};

inline Eigen::Quaterniond yawPitch(double yaw, double pitch) {
    return tracker::quatFromAxisAngle(Eigen::Vector3d::UnitY(), yaw) *
           tracker::quatFromAxisAngle(Eigen::Vector3d::UnitX(), pitch);
}

// Heading (rotation about world up) of q, rad.
inline double yawOf(const Eigen::Quaterniond& q) { return 2.0 * std::atan2(q.y(), q.w()); }

}  // namespace riftlab::test
