// The pose the renderer asks for: the head's orientation and centre-eye position in the world frame at the time a
// frame (or a part of it) will be seen. Frames: world (+Y up), head (+X right, +Y up, -Z forward). Units: m, s.
#pragma once

#include <functional>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <limits>

namespace riftlab::render {

struct HeadPose {
    glm::quat world_from_head{1.0f, 0.0f, 0.0f, 0.0f};  // orientation (w, x, y, z); default identity
    glm::vec3 head_world{0.0f, 1.675f, 0.0f};           // m, centre eye in the world (default: SDK eye height)
    // Diagnostics filled by the provider (NaN when unknown), for the latency print-out:
    double display_t_s = std::numeric_limits<double>::quiet_NaN();        // s, the time the pose was asked for
    double newest_sample_t_s = std::numeric_limits<double>::quiet_NaN();  // s, the newest IMU sample behind it
    double query_t_s = std::numeric_limits<double>::quiet_NaN();          // s, the provider's clock when asked
};

// Returns the (predicted) pose at display_time_s, in the provider's time base. The renderer calls it once per eye
// before drawing the scene, and again (scan-out start and end) just before the distortion pass when timewarp is on.
// It runs on the render thread; it must not block for long.
using PoseProvider = std::function<HeadPose(double display_time_s)>;

// A provider that always answers the same pose (tests, `riftlab render --pose`).
inline PoseProvider fixedPose(const HeadPose& pose) {
    return [pose](double t_s) {
        HeadPose p = pose;
        p.display_t_s = t_s;
        return p;
    };
}

// Orientation from yaw (about +Y, positive turns left), pitch (about +X, positive looks up) and roll (about +Z,
// positive tilts the head to the left), in degrees, composed as world_from_head = yaw * pitch * roll.
glm::quat orientationFromYawPitchRollDeg(double yaw_deg, double pitch_deg, double roll_deg);

}  // namespace riftlab::render
