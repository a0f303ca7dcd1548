// Simulated head motion with ground truth (paper secs. 7-8): minimum-jerk turns, nodding, the paper's fast
// back-and-forth experiment, slow typical motion, slow steady yaw pans, rests, a seated user whose torso leans and
// turns (the two-link model of Fig. 10) and a few walking steps. Frames: world (+Y up, -Z forward at start),
// world_from_head, world_from_torso. Units: s, rad, m. Deterministic: the motion depends on (scenario, seed, duration)
// only.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace riftlab::tracker::sim {

class OrientationSpline;  // trajectory.hpp

// A scalar moved between keyframes by minimum-jerk segments (zero velocity and acceleration at every keyframe):
// x(s) = x0 + (x1 - x0) (10 s^3 - 15 s^4 + 6 s^5). Peak rate 1.875 D/T, peak acceleration 5.774 D/T^2.
// A keyframe may carry a rate instead of zero (a steady pan): the segments next to it are then quintic Hermite
// segments with zero acceleration at both keys (between two keys of the same rate r, D = r T, exactly linear; from
// rest to rate r with D = r T / 2, the rate is the smooth step r (3 s^2 - 2 s^3)).
class MinJerkTrack {
public:
    // Keyframes in increasing time; a repeated value is a rest. rate: units/s at the key.
    void add(double t_s, double value, double rate = 0.0);
    double value(double t_s) const;
    double lastTimeS() const { return keys_.empty() ? 0.0 : keys_.back().t; }
    double lastValue() const { return keys_.empty() ? 0.0 : keys_.back().v; }
    double lastRate() const { return keys_.empty() ? 0.0 : keys_.back().rate; }
    bool empty() const { return keys_.empty(); }

private:
    struct Key {
        double t, v, rate;
    };
    std::vector<Key> keys_;
};

struct HeadTruth {
    double t_s = 0.0;
    Eigen::Quaterniond world_from_head = Eigen::Quaterniond::Identity();
    Eigen::Quaterniond world_from_torso = Eigen::Quaterniond::Identity();
    Eigen::Vector3d position_world = Eigen::Vector3d::Zero();  // m, centre eye relative to its position at t = 0
};

// Body geometry of the simulated user (the tracker's NeckModelParams / TorsoParams defaults).
struct BodyGeometry {
    double torso_length_m = 0.55;          // m, seat to neck pivot
    double neck_to_eye_vertical_m = 0.15;  // m
    double neck_to_eye_forward_m = 0.09;   // m
};

class HeadMotion {
public:
    // Angle tracks in rad: head relative to torso (yaw about +Y, pitch about +X, roll about +Z, applied in that
    // order), torso relative to world, and the seat position in m (plus a walking bob).
    MinJerkTrack head_yaw, head_pitch, head_roll;
    MinJerkTrack torso_yaw, torso_pitch, torso_roll;
    MinJerkTrack seat_x, seat_y, seat_z;
    double bob_amplitude_m = 0.0;                 // m, vertical bob while walking (scaled by the walking speed profile)
    double sway_amplitude_m = 0.0;                // m, lateral sway while walking
    double step_rate_hz = 2.0;                    // steps per second
    double walk_start_s = 0.0, walk_end_s = 0.0;  // the walking segment (bob and sway only inside it)
    // rad, the direction the user faces at t = 0, about +Y from magnetic north (world -Z): the whole motion (torso,
    // head, seat) is turned by it, so the filter has to find north (makeScenario draws it from the seed by default).
    double start_heading_rad = 0.0;
    // s, time of the closest pass of a magnet carried past the head (the magnetometer model's pulse); < 0: none.
    double magnet_time_s = -1.0;
    BodyGeometry body;
    // A recorded head orientation (`sim --trajectory`, trajectory.hpp): when set, world_from_head is
    // R_y(start_heading_rad) * head_trajectory->at(t) and the head tracks are unused; the torso and the seat stay
    // as their tracks say (still, unless set), so the eye moves by the neck model only.
    std::shared_ptr<const OrientationSpline> head_trajectory;

    Eigen::Quaterniond worldFromTorso(double t_s) const;
    Eigen::Quaterniond worldFromHead(double t_s) const;
    Eigen::Vector3d eyeWorld(double t_s) const;  // absolute centre-eye position, m
    HeadTruth truth(double t_s) const;           // position relative to t = 0
    // Gravity-free acceleration of the centre eye, world frame, m/s^2 (central differences of eyeWorld, h = 1 ms).
    Eigen::Vector3d linearAccelerationWorld(double t_s) const;

private:
    double walkEnvelope(double t_s) const;
};

// Scenario names: rest, look_around, nod, fast_back_and_forth, slow_typical, seated, walking, magnet_pass, slow_pan.
std::vector<std::string> scenarioNames();
// One line describing the scenario, for `riftlab sim --list`.
std::string scenarioDescription(const std::string& name);
// Builds the motion of `name` for `duration_s` seconds from `seed`, facing start_heading_rad at t = 0 (none: a
// heading drawn uniformly from the seed, on its own random stream). Error (kInvalidArgument) for an unknown name,
// a duration that is not > 0 or a non-finite heading.
Expected<HeadMotion> makeScenario(const std::string& name, double duration_s, std::uint64_t seed,
                                  std::optional<double> start_heading_rad = std::nullopt);

}  // namespace riftlab::tracker::sim
