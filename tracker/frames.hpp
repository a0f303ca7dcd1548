// The frames riftlab names. A transform `a_from_b` maps b-coordinates into a:
//   world_from_eye = world_from_head * head_from_eye.
//
// - imu:   the DK1 sensor axes in HMD mode: +X right, +Y up, +Z back (toward the face), so forward is -Z. For other
//          recordings (BROAD), the IMU's own axes.
// - head:  centre eye (the retinal centre frame of the paper, sec. 8); same axes as imu on the DK1.
// - neck:  the pivot at the base of the neck (paper eq. 13).
// - world: gravity-aligned, +Y up. With the magnetometer on, -Z points to magnetic north and +X to magnetic east
//          (so X east, Y up, Z south); with it off, yaw is fixed at start.
// - enu:   east-north-up, the earth frame of the BROAD data: enu_from_world maps (x, y, z) to (x, -z, y).
// - eye_left / eye_right, view, clip: render frames (render/).
#pragma once

#include <Eigen/Geometry>

namespace riftlab::tracker {

// The DK1 in HMD mode reports in the head frame directly, so this is the identity; it is kept as the single named
// place where an IMU-to-head axis remap would go.
inline const Eigen::Quaterniond kHeadFromImu = Eigen::Quaterniond::Identity();

// Up in the world frame (gravity points along -kUpWorld; an accelerometer at rest reads +g along it).
inline const Eigen::Vector3d kUpWorld = Eigen::Vector3d::UnitY();

// Magnetic north in the world frame, when the magnetometer sets the heading.
inline const Eigen::Vector3d kNorthWorld = -Eigen::Vector3d::UnitZ();

// enu_from_world: X east -> E, -Z north -> N, Y up -> U. A proper rotation (+90 deg about X).
inline Eigen::Quaterniond enuFromWorld() {
    Eigen::Matrix3d m;
    m << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    return Eigen::Quaterniond(m);
}

}  // namespace riftlab::tracker
