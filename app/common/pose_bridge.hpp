// The single Eigen -> GLM conversion (tracker speaks Eigen doubles, render speaks GLM floats), like Monado's
// m_eigen_interop. Frames are kept: world_from_head stays world_from_head; positions in m.
#pragma once

#include <Eigen/Geometry>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "render/head_pose.hpp"
#include "tracker/tracker.hpp"

namespace riftlab::app {

inline glm::quat toGlm(const Eigen::Quaterniond& q) {
    return glm::quat(static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                     static_cast<float>(q.z()));
}

inline glm::vec3 toGlm(const Eigen::Vector3d& v) {
    return glm::vec3(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}

inline Eigen::Quaterniond toEigen(const glm::quat& q) { return Eigen::Quaterniond(q.w, q.x, q.y, q.z); }

// The tracker's pose as the renderer wants it. The tracker's centre eye is relative to the rest position, which
// sits at rest_head_world in the scene (the scene's eye height above the floor).
inline render::HeadPose toRenderPose(const tracker::HeadPose& pose, const glm::vec3& rest_head_world) {
    render::HeadPose p;
    p.world_from_head = glm::normalize(toGlm(pose.orientation.world_from_head));
    p.head_world = rest_head_world + toGlm(pose.centre_eye_world);
    p.display_t_s = pose.orientation.target_t_s;
    p.newest_sample_t_s = pose.orientation.target_t_s - pose.orientation.horizon_s;
    return p;
}

}  // namespace riftlab::app
