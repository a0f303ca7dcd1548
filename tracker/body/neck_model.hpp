// Neck model (paper eq. 13, DK1 SDK 0.2.x sample defaults, dk1-reference 5b): the head rotates about a pivot at the
// base of the neck, so the centre eye (the paper's retinal centre frame) moves on a sphere around it.
// Frames: world_from_head (head: +X right, +Y up, +Z back), positions in world, m.
#pragma once

#include <Eigen/Geometry>

namespace riftlab::tracker {

struct NeckModelParams {
    bool enabled = true;                   // false: the centre eye stays at the origin (orientation only)
    double neck_to_eye_vertical_m = 0.15;  // m, pivot to centre eye, up (SDK 0.2.x headBaseToEyeHeight)
    double neck_to_eye_forward_m = 0.09;   // m, pivot to centre eye, forward (-Z) (headBaseToEyeProtrusion)
    double ipd_m = 0.064;                  // m, interpupillary distance (SDK profile default)
    double eye_forward_offset_m = 0.0;     // m, each eye ahead (-Z) of the centre eye, head frame
};

enum class Eye { kLeft, kRight };

// The pivot-to-centre-eye vector in the head frame: (0, vertical, -forward) (l_n of eq. 13 plus the SDK's forward
// protrusion).
Eigen::Vector3d neckToEyeHead(const NeckModelParams& params);

// Eq. (13): centre-eye position in the world frame relative to its rest position (head upright, looking along -Z),
// i.e. R * n - n with n = neckToEyeHead(). Zero at rest, like the SDK, which subtracts the eye height again.
Eigen::Vector3d centreEyeWorld(const Eigen::Quaterniond& world_from_head, const NeckModelParams& params);

// Position of one eye in the head frame: -/+ IPD/2 along X (left is -X), eye_forward_offset_m along -Z.
Eigen::Vector3d eyeInHead(Eye eye, const NeckModelParams& params);

// Eye position in the world frame: centreEyeWorld + R * eyeInHead.
Eigen::Vector3d eyeWorld(const Eigen::Quaterniond& world_from_head, Eye eye, const NeckModelParams& params);

}  // namespace riftlab::tracker
