// One IMU sample in the imu frame (see frames.hpp). Units: t_s in s, gyro rad/s, accel m/s^2 (specific force: about
// +9.81 along up at rest), mag in any consistent unit (gauss from the DK1, uT from BROAD), temperature deg C.
#pragma once

#include <Eigen/Core>
#include <limits>

namespace riftlab::tracker {

struct ImuSample {
    // Time at the end of the interval the sample covers, s, on the device timeline. Samples may be irregular: the
    // filter integrates over t_s minus the previous sample's t_s (a DK1 averaged slot covers several ms).
    double t_s = 0.0;
    Eigen::Vector3d gyro_imu = Eigen::Vector3d::Zero();               // rad/s
    Eigen::Vector3d accel_imu = Eigen::Vector3d::Zero();              // m/s^2
    Eigen::Vector3d mag_imu = Eigen::Vector3d::Zero();                // consistent unit, see mag_valid
    double temperature_c = std::numeric_limits<double>::quiet_NaN();  // deg C; NaN when unknown
    bool mag_valid = true;  // false when there is no magnetometer reading for this sample
    // Host-clock time of the sample, s, when a device time filter has mapped it (tracker/dk1); NaN otherwise.
    double host_t_s = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace riftlab::tracker
