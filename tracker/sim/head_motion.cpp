#include "tracker/sim/head_motion.hpp"

#include <algorithm>
#include <cmath>

#include "tracker/math.hpp"
#include "tracker/sim/random.hpp"
#include "tracker/sim/trajectory.hpp"
#include "tracker/units.hpp"

namespace riftlab::tracker::sim {

void MinJerkTrack::add(double t_s, double value, double rate) {
    if (!keys_.empty() && t_s <= keys_.back().t) t_s = keys_.back().t + 1e-6;  // keep strictly increasing
    keys_.push_back({t_s, value, rate});
}

double MinJerkTrack::value(double t) const {
    if (keys_.empty()) return 0.0;
    if (t <= keys_.front().t) return keys_.front().v;
    if (t >= keys_.back().t) return keys_.back().v;
    const auto it = std::upper_bound(keys_.begin(), keys_.end(), t, [](double x, const Key& k) { return x < k.t; });
    const Key& b = *it;
    const Key& a = *(it - 1);
    const double s = (t - a.t) / (b.t - a.t);
    const double s3 = s * s * s;
    const double x = a.v + (b.v - a.v) * s3 * (10.0 - 15.0 * s + 6.0 * s * s);
    if (a.rate == 0.0 && b.rate == 0.0) return x;  // minimum jerk (the same bits as before rates existed)
    // Quintic Hermite with zero acceleration at both keys: the rate terms s - 6 s^3 + 8 s^4 - 3 s^5 (a's) and
    // -4 s^3 + 7 s^4 - 3 s^5 (b's), scaled by the segment's length.
    const double T = b.t - a.t;
    const double ga = s - s3 * (6.0 - 8.0 * s + 3.0 * s * s);
    const double gb = -s3 * (4.0 - 7.0 * s + 3.0 * s * s);
    return x + T * (a.rate * ga + b.rate * gb);
}

namespace {

Eigen::Quaterniond yawPitchRoll(double yaw, double pitch, double roll) {
    return quatFromAxisAngle(Eigen::Vector3d::UnitY(), yaw) * quatFromAxisAngle(Eigen::Vector3d::UnitX(), pitch) *
           quatFromAxisAngle(Eigen::Vector3d::UnitZ(), roll);
}

// Appends a minimum-jerk move to `target` over `move_s`, then a rest of `dwell_s`.
void moveTo(MinJerkTrack& tr, double target, double move_s, double dwell_s) {
    if (tr.empty()) tr.add(0.0, 0.0);
    const double t0 = tr.lastTimeS();
    tr.add(t0 + move_s, target);
    if (dwell_s > 0.0) tr.add(t0 + move_s + dwell_s, target);
}

void restFor(MinJerkTrack& tr, double dwell_s) {
    if (tr.empty()) tr.add(0.0, 0.0);
    tr.add(tr.lastTimeS() + dwell_s, tr.lastValue());
}

constexpr double kDeg = kDegToRad;

// Appends a steady pan at `rate` (units/s, signed) lasting pan_s, its rate eased in and out over ramp_s at either
// end (the smooth step; ramp_s <= pan_s / 2): it moves rate (pan_s - ramp_s).
void panFor(MinJerkTrack& tr, double rate, double pan_s, double ramp_s) {
    if (tr.empty()) tr.add(0.0, 0.0);
    const double t0 = tr.lastTimeS(), x0 = tr.lastValue();
    const double ramp_d = 0.5 * rate * ramp_s;
    tr.add(t0 + ramp_s, x0 + ramp_d, rate);
    tr.add(t0 + pan_s - ramp_s, x0 + ramp_d + rate * (pan_s - 2.0 * ramp_s), rate);
    tr.add(t0 + pan_s, x0 + rate * (pan_s - ramp_s));
}

// Turns to random targets in [lo, hi] rad with a speed-limited duration: T = max(min_s, 1.875 |D| / peak_rate).
void lookAround(MinJerkTrack& tr, Rng& rng, double duration, double lo, double hi, double peak_rate, double min_s,
                double dwell_lo, double dwell_hi) {
    while (tr.lastTimeS() < duration) {
        const double target = rng.uniform(lo, hi);
        const double d = std::abs(target - tr.lastValue());
        const double move_s = std::max(min_s, 1.875 * d / peak_rate);
        moveTo(tr, target, move_s, rng.uniform(dwell_lo, dwell_hi));
    }
}

HeadMotion restScenario(double duration) {
    HeadMotion m;
    restFor(m.head_yaw, duration);
    return m;
}

HeadMotion lookAroundScenario(double duration, Rng& rng) {
    HeadMotion m;
    restFor(m.head_yaw, 1.0);
    restFor(m.head_pitch, 1.0);
    lookAround(m.head_yaw, rng, duration, -80 * kDeg, 80 * kDeg, 150 * kDeg, 0.5, 0.3, 2.0);
    lookAround(m.head_pitch, rng, duration, -30 * kDeg, 20 * kDeg, 80 * kDeg, 0.5, 0.5, 2.5);
    lookAround(m.head_roll, rng, duration, -8 * kDeg, 8 * kDeg, 30 * kDeg, 0.8, 1.0, 3.0);
    return m;
}

HeadMotion nodScenario(double duration, Rng& rng) {
    HeadMotion m;
    restFor(m.head_pitch, 1.0);
    int n = 0;
    while (m.head_pitch.lastTimeS() < duration) {
        const bool up = (n++ % 2) == 0;
        const double target = up ? rng.uniform(10, 18) * kDeg : -rng.uniform(15, 25) * kDeg;
        moveTo(m.head_pitch, target, rng.uniform(0.35, 0.5), rng.uniform(0.05, 0.3));
        if (n % 8 == 0) moveTo(m.head_pitch, 0.0, 0.5, rng.uniform(1.0, 2.0));  // a rest every four nods
    }
    lookAround(m.head_yaw, rng, duration, -15 * kDeg, 15 * kDeg, 30 * kDeg, 1.0, 1.0, 3.0);
    return m;
}

// The paper's experiment: "turning the head back and forth fairly quickly, peak speed about 240 deg/s, peak
// acceleration about 850 deg/s^2". Amplitude 2A of 100-116 deg in T = 0.8-0.95 s gives 1.875 * 2A / T of about
// 200-270 deg/s and 5.774 * 2A / T^2 of about 640-1050 deg/s^2; short dwells at the ends and a rest every ~8 s.
HeadMotion fastBackAndForthScenario(double duration, Rng& rng) {
    HeadMotion m;
    restFor(m.head_yaw, 1.0);
    double side = 1.0;
    double since_rest = 0.0;
    while (m.head_yaw.lastTimeS() < duration) {
        const double amp = rng.uniform(50, 58) * kDeg;
        const double move_s = rng.uniform(0.8, 0.95);
        const bool rest = since_rest > 8.0;
        const double dwell = rest ? rng.uniform(1.0, 2.0) : rng.uniform(0.05, 0.5);
        moveTo(m.head_yaw, side * amp, move_s, dwell);
        since_rest = rest ? 0.0 : since_rest + move_s + dwell;
        side = -side;
    }
    lookAround(m.head_pitch, rng, duration, -6 * kDeg, 6 * kDeg, 20 * kDeg, 1.0, 0.5, 2.0);
    return m;
}

// "Typical, slower motions ... about 60 deg/s, peak acceleration about 500 deg/s^2": moves of 9-14 deg in
// 0.33-0.42 s (1.875 D / T of about 45-80 deg/s, 5.774 D / T^2 of about 300-740 deg/s^2).
HeadMotion slowTypicalScenario(double duration, Rng& rng) {
    HeadMotion m;
    restFor(m.head_yaw, 1.0);
    restFor(m.head_pitch, 1.5);
    while (m.head_yaw.lastTimeS() < duration) {
        double d = rng.uniform(9, 14) * kDeg;
        const double y = m.head_yaw.lastValue();
        const bool toward_centre = std::abs(y) > 40 * kDeg ? true : rng.uniform01() < 0.5;
        const double sign = toward_centre ? (y > 0 ? -1.0 : 1.0) : (y > 0 ? 1.0 : -1.0);
        moveTo(m.head_yaw, y + sign * d, rng.uniform(0.33, 0.42), rng.uniform(0.2, 1.2));
    }
    while (m.head_pitch.lastTimeS() < duration) {
        const double p = m.head_pitch.lastValue();
        const double d = rng.uniform(3, 8) * kDeg;
        moveTo(m.head_pitch, std::clamp(p + (rng.uniform01() < 0.5 ? -d : d), -25 * kDeg, 20 * kDeg),
               rng.uniform(0.3, 0.45), rng.uniform(0.5, 2.0));
    }
    return m;
}

// Seated user (Fig. 10): the torso leans forward/back and sideways and turns on the chair while the head looks
// around relative to the torso.
HeadMotion seatedScenario(double duration, Rng& rng) {
    HeadMotion m;
    for (MinJerkTrack* t : {&m.torso_pitch, &m.torso_roll, &m.torso_yaw}) restFor(*t, 1.0);
    lookAround(m.torso_pitch, rng, duration, -25 * kDeg, 5 * kDeg, 25 * kDeg, 1.2, 0.5, 3.0);
    lookAround(m.torso_roll, rng, duration, -8 * kDeg, 8 * kDeg, 12 * kDeg, 1.2, 1.0, 4.0);
    lookAround(m.torso_yaw, rng, duration, -35 * kDeg, 35 * kDeg, 40 * kDeg, 1.0, 1.0, 4.0);
    restFor(m.head_yaw, 1.0);
    lookAround(m.head_yaw, rng, duration, -50 * kDeg, 50 * kDeg, 120 * kDeg, 0.5, 0.3, 2.0);
    lookAround(m.head_pitch, rng, duration, -25 * kDeg, 15 * kDeg, 60 * kDeg, 0.5, 0.5, 2.5);
    return m;
}

// A few steps: stand still 2 s, walk 2.4 m forward (-Z) in 3 s (6 steps at 2 Hz, 2 cm bob, 1.5 cm sway), then
// look around.
HeadMotion walkingScenario(double duration, Rng& rng) {
    HeadMotion m;
    const double start = std::min(2.0, 0.2 * duration);
    const double walk = std::min(3.0, 0.6 * duration);
    restFor(m.seat_z, start);
    moveTo(m.seat_z, -0.8 * walk, walk, 0.0);
    m.walk_start_s = start;
    m.walk_end_s = start + walk;
    m.bob_amplitude_m = 0.02;
    m.sway_amplitude_m = 0.015;
    m.step_rate_hz = 2.0;
    lookAround(m.head_yaw, rng, duration, -20 * kDeg, 20 * kDeg, 60 * kDeg, 0.6, 0.5, 2.0);
    lookAround(m.head_pitch, rng, duration, -15 * kDeg, 5 * kDeg, 40 * kDeg, 0.6, 0.5, 2.0);
    return m;
}

// Slow steady yaw pans (the case a gyro-only rest detector takes for rest): after 0.2-0.5 s still, pans of 1-2 deg/s
// lasting 10-20 s (rate, length and direction drawn; back toward the centre beyond 30 deg), the rate eased in and
// out over 0.5 s, each followed by 2-5 s perfectly still. Pitch and roll drift by at most 1.5 / 1 deg over each pan
// (minimum jerk over the whole pan: below 0.3 deg/s) and hold still through the rests.
HeadMotion slowPanScenario(double duration, Rng& rng) {
    HeadMotion m;
    constexpr double kRampS = 0.5;
    const double start = rng.uniform(0.2, 0.5);
    for (MinJerkTrack* t : {&m.head_yaw, &m.head_pitch, &m.head_roll}) restFor(*t, start);
    while (m.head_yaw.lastTimeS() < duration) {
        const double y = m.head_yaw.lastValue();
        const double rate = rng.uniform(1.0, 2.0) * kDeg;
        const double pan_s = rng.uniform(10.0, 20.0);
        const bool toward_centre = std::abs(y) > 30 * kDeg || rng.uniform01() < 0.5;
        const double sign = toward_centre ? (y > 0 ? -1.0 : 1.0) : (y > 0 ? 1.0 : -1.0);
        const double t0 = m.head_yaw.lastTimeS();
        panFor(m.head_yaw, sign * rate, pan_s, kRampS);
        const double pitch = std::clamp(m.head_pitch.lastValue() + rng.uniform(-1.5, 1.5) * kDeg, -4 * kDeg, 4 * kDeg);
        const double roll = std::clamp(m.head_roll.lastValue() + rng.uniform(-1.0, 1.0) * kDeg, -3 * kDeg, 3 * kDeg);
        m.head_pitch.add(t0 + pan_s, pitch);  // the three tracks end together, at t0 (after the rest)
        m.head_roll.add(t0 + pan_s, roll);
        const double rest = rng.uniform(2.0, 5.0);
        for (MinJerkTrack* t : {&m.head_yaw, &m.head_pitch, &m.head_roll}) restFor(*t, rest);
    }
    return m;
}

}  // namespace

Eigen::Quaterniond HeadMotion::worldFromTorso(double t) const {
    return yawPitchRoll(start_heading_rad + torso_yaw.value(t), torso_pitch.value(t), torso_roll.value(t));
}

Eigen::Quaterniond HeadMotion::worldFromHead(double t) const {
    if (head_trajectory) {
        return (quatFromAxisAngle(Eigen::Vector3d::UnitY(), start_heading_rad) * head_trajectory->at(t)).normalized();
    }
    return (worldFromTorso(t) * yawPitchRoll(head_yaw.value(t), head_pitch.value(t), head_roll.value(t))).normalized();
}

double HeadMotion::walkEnvelope(double t) const {
    if (!(walk_end_s > walk_start_s) || t <= walk_start_s || t >= walk_end_s) return 0.0;
    const double s = (t - walk_start_s) / (walk_end_s - walk_start_s);
    return 16.0 * s * s * (1.0 - s) * (1.0 - s);  // the minimum-jerk speed profile's shape, peak 1 at mid-walk
}

Eigen::Vector3d HeadMotion::eyeWorld(double t) const {
    Eigen::Vector3d seat(seat_x.value(t), seat_y.value(t), seat_z.value(t));
    const double env = walkEnvelope(t);
    if (env > 0.0) {
        const double ph = 2.0 * kPi * step_rate_hz * (t - walk_start_s);
        seat.y() += bob_amplitude_m * env * std::sin(ph);
        seat.x() += sway_amplitude_m * env * std::sin(0.5 * ph);
    }
    if (start_heading_rad != 0.0) seat = Eigen::AngleAxisd(start_heading_rad, Eigen::Vector3d::UnitY()) * seat;
    const Eigen::Vector3d neck(0.0, body.neck_to_eye_vertical_m, -body.neck_to_eye_forward_m);
    return seat + worldFromTorso(t) * Eigen::Vector3d(0.0, body.torso_length_m, 0.0) + worldFromHead(t) * neck;
}

HeadTruth HeadMotion::truth(double t) const {
    HeadTruth h;
    h.t_s = t;
    h.world_from_head = worldFromHead(t);
    h.world_from_torso = worldFromTorso(t);
    h.position_world = eyeWorld(t) - eyeWorld(0.0);
    return h;
}

Eigen::Vector3d HeadMotion::linearAccelerationWorld(double t) const {
    constexpr double h = 1e-3;
    return (eyeWorld(t + h) - 2.0 * eyeWorld(t) + eyeWorld(t - h)) / (h * h);
}

std::vector<std::string> scenarioNames() {
    return {"rest",    "look_around", "nod",     "fast_back_and_forth", "slow_typical", "seated",
            "walking", "magnet_pass", "slow_pan"};
}

std::string scenarioDescription(const std::string& name) {
    if (name == "rest") return "head still (sensor errors only)";
    if (name == "look_around") return "minimum-jerk turns to random targets (yaw +-80 deg, pitch -30..20 deg), rests";
    if (name == "nod") return "nodding (pitch +10..18 / -15..25 deg in 0.35-0.5 s), small yaw, rests";
    if (name == "fast_back_and_forth")
        return "the paper's experiment: yaw back and forth, peak ~240 deg/s, ~850 deg/s^2, short dwells, rests";
    if (name == "slow_typical") return "typical slow motion: 9-14 deg turns, ~60 deg/s, ~500 deg/s^2, rests";
    if (name == "seated") return "seated user: torso leans and turns (two-link model, Fig. 10), head looks around";
    if (name == "walking") return "stand 2 s, walk 2.4 m in 3 s (2 cm bob, 1.5 cm sway), look around";
    if (name == "magnet_pass") return "look_around while a magnet passes the head (closest at 10 s, ~4 s disturbed)";
    if (name == "slow_pan") return "slow steady yaw pans: 1-2 deg/s for 10-20 s, 2-5 s still between, small pitch/roll";
    return "";
}

Expected<HeadMotion> makeScenario(const std::string& name, double duration_s, std::uint64_t seed,
                                  std::optional<double> start_heading_rad) {
    if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
        return makeError(ErrorCode::kInvalidArgument, "simulation length must be > 0 s");
    }
    if (start_heading_rad && !std::isfinite(*start_heading_rad)) {
        return makeError(ErrorCode::kInvalidArgument, "start heading must be a finite angle");
    }
    // The motion and the heading have their own streams, so sensor options never change the motion of a seed.
    Rng rng(seed ^ 0x6d6f74696f6e0000ULL);
    Rng heading_rng(seed ^ 0x68656164696e6700ULL);
    const double heading = start_heading_rad ? *start_heading_rad : heading_rng.uniform(-kPi, kPi);
    const double d = duration_s + 1.0;  // tracks run a little past the end
    const auto made = [heading](HeadMotion m) -> Expected<HeadMotion> {
        m.start_heading_rad = heading;
        return m;
    };
    if (name == "rest") return made(restScenario(d));
    if (name == "look_around") return made(lookAroundScenario(d, rng));
    if (name == "nod") return made(nodScenario(d, rng));
    if (name == "fast_back_and_forth") return made(fastBackAndForthScenario(d, rng));
    if (name == "slow_typical") return made(slowTypicalScenario(d, rng));
    if (name == "seated") return made(seatedScenario(d, rng));
    if (name == "walking") return made(walkingScenario(d, rng));
    if (name == "slow_pan") return made(slowPanScenario(d, rng));
    if (name == "magnet_pass") {
        HeadMotion m = lookAroundScenario(d, rng);
        m.magnet_time_s = std::min(10.0, 0.5 * duration_s);
        return made(std::move(m));
    }
    std::string list;
    for (const auto& n : scenarioNames()) list += (list.empty() ? "" : ", ") + n;
    return makeError(ErrorCode::kInvalidArgument, "unknown scenario '" + name + "' (known: " + list + ")");
}

}  // namespace riftlab::tracker::sim
