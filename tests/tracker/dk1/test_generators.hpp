// Test-only sample generators for the DK1 emulator: a smooth, kinematically consistent rotation (gyro integrated to
// the orientation that gives accel and mag), deterministic. Frames: imu (HMD mode), world +Y up; SI, mag in gauss.
#pragma once

#include <cmath>

#include "tracker/math.hpp"
#include "tracker/sim/sample_generator.hpp"
#include "tracker/units.hpp"

namespace riftlab::test {

class SmoothRotationGenerator : public tracker::sim::SampleGenerator {
public:
    // scale multiplies the angular rates (1: peaks of about 1.5 rad/s, like an ordinary head turn).
    explicit SmoothRotationGenerator(double scale = 1.0) : scale_(scale) {}

    tracker::ImuSample next() override {
        ++i_;
        const double t = static_cast<double>(i_) * 1e-3;
        const Eigen::Vector3d w = rate(t);
        world_from_imu_ = (world_from_imu_ * tracker::quatFromRotationVector(w * 1e-3)).normalized();
        tracker::ImuSample s;
        s.t_s = t;
        s.gyro_imu = w;
        const Eigen::Matrix3d imu_from_world = world_from_imu_.conjugate().toRotationMatrix();
        s.accel_imu = imu_from_world * Eigen::Vector3d(0.0, kStandardGravity, 0.0);
        s.mag_imu = imu_from_world * Eigen::Vector3d(0.05, -0.4, -0.2);  // gauss: north along -Z, dipping down
        s.temperature_c = 30.0 + 2.0 * std::sin(2.0 * kPi * t / 300.0);
        return s;
    }
    double periodS() const override { return 1e-3; }
    Eigen::Vector3d rate(double t) const {
        return scale_ * Eigen::Vector3d(1.0 * std::sin(2.0 * kPi * 0.30 * t),
                                        1.5 * std::sin(2.0 * kPi * 0.21 * t + 1.0),
                                        0.6 * std::sin(2.0 * kPi * 0.47 * t + 2.0));
    }
    Eigen::Quaterniond worldFromImu() const { return world_from_imu_; }

private:
    double scale_;
    long i_ = 0;
    Eigen::Quaterniond world_from_imu_ = Eigen::Quaterniond::Identity();
};

}  // namespace riftlab::test
