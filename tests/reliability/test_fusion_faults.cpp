// Fault injection at the filter's input: NaN and infinity in any channel, time jumping back, standing still and
// leaping forward. The filter must skip and count what it cannot use, and its orientation must stay finite and
// unit-length whatever it is fed.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "tests/reliability/reliability_support.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/math.hpp"

namespace {

using riftlab::test::isFiniteUnit;
using riftlab::tracker::Fusion;
using riftlab::tracker::ImuSample;
using riftlab::tracker::SampleStatus;

ImuSample still(double t) {
    ImuSample s;
    s.t_s = t;
    s.gyro_imu = Eigen::Vector3d(0.0, 0.3, 0.0);  // a slow turn, so a bad sample would show
    s.accel_imu = Eigen::Vector3d(0.0, 9.80665, 0.0);
    s.mag_imu = Eigen::Vector3d(0.0, -0.43, -0.25);
    s.temperature_c = 30.0;
    return s;
}

}  // namespace

TEST_CASE("filter fault: NaN or infinity in time, gyro, accel or mag never reaches the orientation",
          "[reliability][fusion]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (double bad : {nan, inf, -inf}) {
        for (int channel = 0; channel < 4; ++channel) {
            INFO("value " << bad << " in channel " << channel);
            Fusion f;
            for (int i = 1; i <= 100; ++i) f.update(still(i * 0.001));
            ImuSample s = still(0.101);
            if (channel == 0) s.t_s = bad;
            if (channel == 1) s.gyro_imu.y() = bad;
            if (channel == 2) s.accel_imu.x() = bad;
            if (channel == 3) s.mag_imu.z() = bad;
            f.update(s);
            for (int i = 102; i <= 200; ++i) f.update(still(i * 0.001));
            CHECK(isFiniteUnit(f.worldFromImu()));
            CHECK(f.angularVelocityImu().allFinite());
            // Time and gyro are needed for every update: such a sample is skipped and counted.
            if (channel <= 1) CHECK(f.diagnostics().rejected_samples == 1);
            CHECK(f.diagnostics().samples + f.diagnostics().rejected_samples == 200);
        }
    }
}

TEST_CASE("filter fault: time jumping back or standing still is skipped and counted", "[reliability][fusion]") {
    Fusion f;
    for (int i = 1; i <= 500; ++i) f.update(still(i * 0.001));
    const Eigen::Quaterniond before = f.worldFromImu();
    CHECK(f.update(still(0.5)) == SampleStatus::kDuplicateTime);  // repeat, then jumps back
    for (double t : {0.499, 0.2, -5.0, 0.0}) CHECK(f.update(still(t)) == SampleStatus::kTimeBackwards);
    CHECK(f.diagnostics().rejected_samples == 5);
    CHECK(riftlab::tracker::angleBetween(f.worldFromImu(), before) == 0.0);
    CHECK(f.update(still(0.501)) == SampleStatus::kUsed);  // the timeline goes on where it was
    CHECK(f.diagnostics().samples == 501);
    CHECK(isFiniteUnit(f.worldFromImu()));
}

TEST_CASE("filter fault: a jump forward in time keeps the orientation finite and unit", "[reliability][fusion]") {
    for (double jump : {0.1, 10.0, 3600.0, 1e9}) {
        INFO("jump " << jump << " s");
        Fusion f;
        for (int i = 1; i <= 100; ++i) f.update(still(i * 0.001));
        f.update(still(0.1 + jump));
        for (int i = 1; i <= 100; ++i) f.update(still(0.1 + jump + i * 0.001));
        CHECK(isFiniteUnit(f.worldFromImu()));
        CHECK(f.diagnostics().samples + f.diagnostics().rejected_samples == 201);
    }
}
