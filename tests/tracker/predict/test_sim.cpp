// Simulated head and DK1 sensors: determinism, scenario figures, sensor model.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "tests/support/matchers.hpp"
#include "tracker/math.hpp"
#include "tracker/sim/imu_model.hpp"
#include "tracker/units.hpp"

using namespace riftlab;
using namespace riftlab::tracker;
using namespace riftlab::tracker::sim;
using riftlab::test::IsNearRotation;

namespace {
std::vector<double> run(const std::string& scenario, std::uint64_t seed, int n, const ImuModelParams& p = {}) {
    SimulatedImu imu(*makeScenario(scenario, n * 1e-3, seed), p, seed);
    std::vector<double> v;
    for (int i = 0; i < n; ++i) {
        const ImuSample s = imu.next();
        for (double x : {s.t_s, s.gyro_imu.x(), s.gyro_imu.y(), s.gyro_imu.z(), s.accel_imu.x(), s.accel_imu.y(),
                         s.accel_imu.z(), s.mag_imu.x(), s.mag_imu.y(), s.mag_imu.z(), s.temperature_c}) {
            v.push_back(x);
        }
    }
    return v;
}
}  // namespace

TEST_CASE("same seed, same bytes; another seed, other bytes", "[sim]") {
    for (const std::string& name : scenarioNames()) {
        INFO(name);
        const auto a = run(name, 7, 3000), b = run(name, 7, 3000), c = run(name, 8, 3000);
        REQUIRE(a.size() == b.size());
        CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
        CHECK(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)) != 0);
    }
}

TEST_CASE("unknown scenarios and bad durations are errors", "[sim]") {
    CHECK_FALSE(makeScenario("moonwalk", 10, 1).ok());
    CHECK_FALSE(makeScenario("rest", 0, 1).ok());
    CHECK_FALSE(makeScenario("rest", std::nan(""), 1).ok());
}

TEST_CASE("DK1 quantisation: 1e-4 steps, wrap at the 21-bit range", "[sim]") {
    CHECK(quantizeDk1(1.23456) == Approx(1.2346).margin(1e-12));
    CHECK(quantizeDk1(-0.00004) == Approx(0.0).margin(1e-12));
    CHECK(quantizeDk1(104.8575) == Approx(104.8575).margin(1e-9));
    CHECK(quantizeDk1(104.8576) == Approx(-104.8576).margin(1e-9));  // 2^20 counts wraps to -2^20
}

TEST_CASE("fast back-and-forth has the paper's peak rate and acceleration", "[sim]") {
    const HeadMotion m = *makeScenario("fast_back_and_forth", 30.0, 3);
    double peak_w = 0, peak_a = 0;
    const double dt = 1e-3;
    for (int i = 1; i < 30000; ++i) {
        const double t = i * dt;
        const Eigen::Vector3d w0 = rotationVectorFromQuat(m.worldFromHead(t - dt).conjugate() * m.worldFromHead(t));
        const Eigen::Vector3d w1 = rotationVectorFromQuat(m.worldFromHead(t).conjugate() * m.worldFromHead(t + dt));
        peak_w = std::max(peak_w, w1.norm() / dt);
        peak_a = std::max(peak_a, (w1 - w0).norm() / (dt * dt));
    }
    CHECK(peak_w * kRadToDeg > 200.0);
    CHECK(peak_w * kRadToDeg < 290.0);
    CHECK(peak_a * kRadToDeg > 700.0);
    CHECK(peak_a * kRadToDeg < 1150.0);
}

TEST_CASE("ideal sensors: the gyro integrates to the truth, the accelerometer reads g up at rest", "[sim]") {
    ImuModelParams p;
    p.errors_enabled = false;
    p.quantize = false;
    SimulatedImu imu(*makeScenario("look_around", 5.0, 11), p, 11);
    // Integrating each sample's rate over its interval (paper eq. 2) reproduces the truth: the simulated gyro is
    // the mean rate of the interval.
    Eigen::Quaterniond q = imu.motion().worldFromHead(0.0);  // the start heading is drawn from the seed
    for (int i = 0; i < 5000; ++i) q = (q * quatFromRotationVector(imu.next().gyro_imu * 1e-3)).normalized();
    CHECK_THAT(q, IsNearRotation(imu.truth().world_from_head, 1e-7));  // rounding over 5000 steps

    SimulatedImu still(*makeScenario("rest", 1.0, 1), p, 1);
    const ImuSample s = still.next();
    CHECK((s.accel_imu - Eigen::Vector3d(0, 9.80665, 0)).norm() < 1e-6);
    // Earth field: 0.48 G at 62 deg down plus the indoor field.
    CHECK(s.mag_imu.y() < -0.3);
}

TEST_CASE("the start heading is drawn from the seed unless given, and turns the whole motion", "[sim]") {
    const HeadMotion a = *makeScenario("look_around", 5.0, 11);
    const HeadMotion b = *makeScenario("look_around", 5.0, 11);
    const HeadMotion c = *makeScenario("look_around", 5.0, 12);
    CHECK(a.start_heading_rad == b.start_heading_rad);
    CHECK(a.start_heading_rad != c.start_heading_rad);
    CHECK(std::abs(a.start_heading_rad) <= kPi);
    const HeadMotion north = *makeScenario("look_around", 5.0, 11, 0.0);
    const HeadMotion east = *makeScenario("look_around", 5.0, 11, -0.5 * kPi);
    // The same motion turned about up: orientation and position.
    const Eigen::Quaterniond turn = quatFromAxisAngle(Eigen::Vector3d::UnitY(), -0.5 * kPi);
    for (double t : {0.0, 1.7, 4.2}) {
        CHECK(angleBetween(east.worldFromHead(t), turn * north.worldFromHead(t)) < 1e-12);
        CHECK((east.eyeWorld(t) - turn * north.eyeWorld(t)).norm() < 1e-12);
    }
    CHECK_FALSE(makeScenario("look_around", 5.0, 11, std::nan("")).ok());
    // The magnet scenario carries its pass into the sensor model.
    const HeadMotion m = *makeScenario("magnet_pass", 30.0, 1);
    CHECK(m.magnet_time_s == Approx(10.0));
    SimulatedImu imu(m, ImuModelParams{}, 1);
    CHECK(imu.params().mag.magnet_enabled);
}

TEST_CASE("sensor errors: bias, noise and quantised values are present", "[sim]") {
    SimulatedImu imu(*makeScenario("rest", 2.0, 5), ImuModelParams{}, 5);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    double max_step = 0;
    Eigen::Vector3d prev_mag = Eigen::Vector3d::Zero();
    int mag_changes = 0;
    for (int i = 0; i < 2000; ++i) {
        const ImuSample s = imu.next();
        mean += s.gyro_imu / 2000.0;
        max_step = std::max(max_step, std::abs(s.gyro_imu.x() * 1e4 - std::round(s.gyro_imu.x() * 1e4)));
        if ((s.mag_imu - prev_mag).norm() > 0) ++mag_changes;
        prev_mag = s.mag_imu;
    }
    CHECK((mean - imu.trueGyroBias()).norm() < 2e-4);  // noise averages out to the bias
    CHECK(imu.trueGyroBias().norm() > 0.0);
    CHECK(max_step < 1e-6);                       // on the 1e-4 grid
    CHECK(mag_changes == Approx(440).margin(3));  // 220 Hz for 2 s
}

TEST_CASE("seated scenario: the head moves like the two-link model", "[sim]") {
    const HeadMotion m = *makeScenario("seated", 60.0, 2);
    double max_dist = 0;
    for (int i = 0; i <= 600; ++i) max_dist = std::max(max_dist, m.truth(i * 0.1).position_world.norm());
    CHECK(max_dist > 0.1);  // the torso does lean
    CHECK(max_dist < 2.0 * (0.55 + std::hypot(0.15, 0.09)));
}

TEST_CASE("slow pan: steady 1-2 deg/s yaw pans of 10-20 s, still rests between, moving within 1 s", "[sim]") {
    // Sampled every 10 ms over 300 s: the yaw rate is the world-up part of the head's angular velocity.
    constexpr double dt = 0.01, seconds = 300.0;
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        INFO("seed " << seed);
        const HeadMotion m = *makeScenario("slow_pan", seconds, seed);
        const HeadMotion again = *makeScenario("slow_pan", seconds, seed);
        double first_move_s = -1.0, max_speed = 0.0;
        int pans = 0, rests = 0, positive = 0, negative = 0;
        double segment_start = 0.0, steady = 0.0, moving = 0.0;
        bool was_moving = false;
        for (int i = 0; i * dt < seconds; ++i) {
            const double t = i * dt;
            CHECK(angleBetween(m.worldFromHead(t), again.worldFromHead(t)) == 0.0);  // deterministic
            const Eigen::Vector3d w_world =
                rotationVectorFromQuat(m.worldFromHead(t + dt) * m.worldFromHead(t).conjugate()) / dt;
            const double speed = w_world.norm() * kRadToDeg, yaw_rate = w_world.y() * kRadToDeg;
            max_speed = std::max(max_speed, speed);
            const bool is_moving = speed > 1e-6;
            if (is_moving && first_move_s < 0) first_move_s = t;
            if (is_moving) {
                moving += dt;
                if (std::abs(yaw_rate) >= 1.0 && std::abs(yaw_rate) <= 2.0 + 1e-9) steady += dt;
                (yaw_rate > 0 ? positive : negative) += 1;
            }
            if (is_moving != was_moving && t > 0) {
                const double length = t - segment_start;
                if (was_moving) {
                    ++pans;
                    INFO("pan ending at " << t << " s, " << length << " s long");
                    CHECK(length >= 10.0 - 2 * dt);
                    CHECK(length <= 20.0 + 2 * dt);
                } else if (segment_start > 0) {  // a rest between two pans: the head perfectly still
                    ++rests;
                    INFO("rest ending at " << t << " s, " << length << " s long");
                    CHECK(length >= 2.0 - 2 * dt);
                    CHECK(length <= 5.0 + 2 * dt);
                    CHECK(angleBetween(m.worldFromHead(segment_start + dt), m.worldFromHead(t - dt)) < 1e-12);
                }
                segment_start = t;
            }
            was_moving = is_moving;
        }
        INFO("first movement " << first_move_s << " s, " << pans << " pans, " << rests << " rests, max speed "
                               << max_speed << " deg/s, steady " << steady << " of " << moving << " s moving");
        CHECK(first_move_s >= 0.0);
        CHECK(first_move_s < 1.0);
        CHECK(pans >= 10);  // 300 s of pans of at most 25 s with their rests
        CHECK(rests >= pans - 1);
        CHECK(max_speed < 2.2);        // yaw at most 2 deg/s, pitch and roll drifting below 0.3 deg/s
        CHECK(steady > 0.9 * moving);  // the yaw rate within 1-2 deg/s but for the 0.5 s ramps of each pan
        CHECK(positive > 0);           // both directions
        CHECK(negative > 0);
    }
    // Another seed, other pans.
    CHECK(angleBetween(makeScenario("slow_pan", 60.0, 1, 0.0)->worldFromHead(30.0),
                       makeScenario("slow_pan", 60.0, 2, 0.0)->worldFromHead(30.0)) > 1e-3);
}
