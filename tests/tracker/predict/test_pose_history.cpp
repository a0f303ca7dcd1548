#include <catch2/catch.hpp>

#include "tests/support/matchers.hpp"
#include "tracker/math.hpp"
#include "tracker/predict/pose_history.hpp"
#include "tracker/units.hpp"

using namespace riftlab;
using namespace riftlab::tracker;
using riftlab::test::IsNearRotation;

namespace {
// Constant rate about a fixed axis: orientation at t is exp(omega t).
const Eigen::Vector3d kOmega(0.3, -1.2, 0.5);
Eigen::Quaterniond at(double t) { return quatFromRotationVector(kOmega * t); }

PoseHistory filled(std::size_t capacity, int n) {
    PoseHistory h(capacity);
    for (int i = 0; i < n; ++i) {
        const double t = 1.0 + i * 1e-3;
        REQUIRE(h.push({t, at(t), kOmega}));
    }
    return h;
}
}  // namespace

TEST_CASE("empty history and non-finite queries are invalid", "[predict][history]") {
    PoseHistory h(8);
    CHECK(h.at(1.0).status == PoseStatus::kInvalid);
    h.push({1.0, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()});
    CHECK(h.at(std::nan("")).status == PoseStatus::kInvalid);
}

TEST_CASE("exact and interpolated queries inside the history", "[predict][history]") {
    const PoseHistory h = filled(64, 20);
    const PoseQuery e = h.at(1.005);
    CHECK(e.status == PoseStatus::kExact);
    CHECK_THAT(e.pose.world_from_head, IsNearRotation(at(1.005), 1e-12));
    const PoseQuery q = h.at(1.0053);
    CHECK(q.status == PoseStatus::kInterpolated);
    // Slerp between samples of a constant-rate motion is exact.
    CHECK_THAT(q.pose.world_from_head, IsNearRotation(at(1.0053), 1e-9));
    CHECK((q.pose.omega_head - kOmega).norm() < 1e-12);
}

TEST_CASE("past the newest sample the history extrapolates", "[predict][history]") {
    const PoseHistory h = filled(64, 20);
    const PoseQuery p = h.at(1.019 + 0.030);
    CHECK(p.status == PoseStatus::kPredicted);
    CHECK_THAT(p.pose.world_from_head, IsNearRotation(at(1.049), 1e-9));
    const PoseQuery b = h.at(0.990);
    CHECK(b.status == PoseStatus::kBeforeStart);
    CHECK_THAT(b.pose.world_from_head, IsNearRotation(at(0.990), 1e-9));
}

TEST_CASE("the ring buffer keeps the newest entries and refuses time going backwards", "[predict][history]") {
    PoseHistory h = filled(8, 20);
    CHECK(h.size() == 8);
    CHECK(h.oldest().t_s == Approx(1.012));
    CHECK(h.newest().t_s == Approx(1.019));
    CHECK(h.at(1.0115).status == PoseStatus::kBeforeStart);
    CHECK(h.at(1.0155).status == PoseStatus::kInterpolated);
    CHECK_FALSE(h.push({1.019, at(1.019), kOmega}));
    CHECK_FALSE(h.push({1.010, at(1.010), kOmega}));
    CHECK_FALSE(h.push({1.030, Eigen::Quaterniond(std::nan(""), 0, 0, 0), kOmega}));
    CHECK(h.rejectedCount() == 3);
    CHECK(h.size() == 8);
}
