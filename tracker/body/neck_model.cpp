#include "tracker/body/neck_model.hpp"

namespace riftlab::tracker {

Eigen::Vector3d neckToEyeHead(const NeckModelParams& p) {
    return {0.0, p.neck_to_eye_vertical_m, -p.neck_to_eye_forward_m};
}

Eigen::Vector3d centreEyeWorld(const Eigen::Quaterniond& world_from_head, const NeckModelParams& p) {
    if (!p.enabled) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d n = neckToEyeHead(p);
    return world_from_head * n - n;
}

Eigen::Vector3d eyeInHead(Eye eye, const NeckModelParams& p) {
    const double half = 0.5 * p.ipd_m;
    return {eye == Eye::kLeft ? -half : half, 0.0, -p.eye_forward_offset_m};
}

Eigen::Vector3d eyeWorld(const Eigen::Quaterniond& world_from_head, Eye eye, const NeckModelParams& p) {
    return centreEyeWorld(world_from_head, p) + world_from_head * eyeInHead(eye, p);
}

}  // namespace riftlab::tracker
