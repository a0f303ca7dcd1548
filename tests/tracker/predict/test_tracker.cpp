// The Tracker facade and the prediction evaluation on closed-form motions.
#include <catch2/catch.hpp>

#include "tests/support/matchers.hpp"
#include "tracker/eval/prediction_eval.hpp"
#include "tracker/math.hpp"
#include "tracker/tracker.hpp"
#include "tracker/units.hpp"

using namespace riftlab;
using namespace riftlab::tracker;
using riftlab::test::IsNearRotation;

namespace {
ImuSample gyroSample(int i, const Eigen::Vector3d& w) {
    ImuSample s;
    s.t_s = i * 1e-3;
    s.gyro_imu = w;
    s.accel_imu = Eigen::Vector3d(0, 9.80665, 0);
    return s;
}
}  // namespace

TEST_CASE("tracker predicts to absolute target times and says how", "[tracker]") {
    TrackerParams p;
    p.prediction.kind = PredictorKind::kConstantVelocity;
    Tracker t(p);
    CHECK(t.predict(0.1).status == PoseStatus::kInvalid);
    const Eigen::Vector3d w(0, 1.5, 0);
    for (int i = 0; i <= 500; ++i) t.addSample(gyroSample(i, w));
    const TrackerPrediction ahead = t.predict(0.5 + 0.03);
    CHECK(ahead.status == PoseStatus::kPredicted);
    CHECK(ahead.horizon_s == Approx(0.03));
    CHECK(ahead.horizon_used_s == Approx(0.03));
    // The filter integrates from the first sample: 0.5 s at 1.5 rad/s, then 30 ms more.
    CHECK_THAT(ahead.world_from_head, IsNearRotation(quatFromRotationVector(w * 0.53), 1e-6));
    const TrackerPrediction past = t.predict(0.4005);
    CHECK(past.status == PoseStatus::kInterpolated);
    CHECK_THAT(past.world_from_head, IsNearRotation(quatFromRotationVector(w * 0.4005), 1e-6));
    CHECK(t.predict(0.5).status == PoseStatus::kExact);
    CHECK((ahead.omega_world - w).norm() < 1e-9);
}

TEST_CASE("tracker eye positions use the neck model; recenter removes yaw only", "[tracker]") {
    Tracker t;
    const Eigen::Vector3d w(0, kPi / 2, 0);  // 90 deg in 1 s
    for (int i = 0; i <= 1000; ++i) t.addSample(gyroSample(i, i <= 1000 ? w : Eigen::Vector3d::Zero()));
    const HeadPose hp = t.headPose(1.0);
    CHECK((hp.eye_right_world - hp.eye_left_world).norm() == Approx(t.params().neck.ipd_m));
    CHECK(hp.centre_eye_world.x() == Approx(-0.09).margin(1e-3));  // turned 90 deg left
    t.recenter();
    const HeadPose rc = t.headPose(1.0);
    CHECK_THAT(rc.orientation.world_from_head, IsNearRotation(Eigen::Quaterniond::Identity(), 1e-6));
    CHECK(t.diagnostics().recentred);
}

TEST_CASE("tracker counts bad samples and never returns NaN", "[tracker]") {
    Tracker t;
    for (int i = 0; i <= 100; ++i) t.addSample(gyroSample(i, Eigen::Vector3d(0.2, 0, 0)));
    ImuSample bad = gyroSample(101, Eigen::Vector3d(std::nan(""), 0, 0));
    t.addSample(bad);
    t.addSample(gyroSample(50, Eigen::Vector3d(0.2, 0, 0)));  // time going backwards
    CHECK(t.diagnostics().fusion.rejected_samples == 2);
    CHECK(isFinite(t.predict(0.2).world_from_head));
    CHECK(t.predict(std::nan("")).status == PoseStatus::kInvalid);
    TrackerParams bad_params;
    bad_params.prediction.velocity_window = 0;
    CHECK_FALSE(t.setParams(bad_params).ok());
}

TEST_CASE("prediction evaluation on constant rate: none lags by omega h, velocity is exact", "[predict][eval]") {
    eval::OrientationTrack tr;
    const Eigen::Vector3d w(0, 2.0, 0);  // 115 deg/s
    for (int i = 0; i <= 3000; ++i) {
        const double t = i * 1e-3;
        tr.samples.push_back({t, quatFromRotationVector(w * t), w, true});
    }
    auto set = eval::defaultPredictorSet();
    eval::PredictionEvalParams ep;
    ep.horizons_s = {0.02, 0.04};
    const auto res = eval::evaluatePrediction({&tr}, set, ep);
    REQUIRE(res.size() == 8);
    CHECK(res[0].predictor == "none");
    CHECK(res[0].mean_deg == Approx(2.0 * 0.02 * kRadToDeg).epsilon(1e-6));
    CHECK(res[1].worst_deg == Approx(2.0 * 0.04 * kRadToDeg).epsilon(1e-6));
    for (std::size_t k = 2; k < res.size(); ++k) {
        INFO(res[k].predictor << " " << res[k].horizon_s);
        CHECK(res[k].worst_deg < 1e-5);
    }
    CHECK(res[0].count == 3000 - 500 - 20 + 1);
    CHECK(res[0].rest_count == 0);  // never still
}

TEST_CASE("rest jitter: a noisy still track", "[predict][eval]") {
    eval::OrientationTrack tr;
    std::uint64_t x = 12345;
    for (int i = 0; i <= 4000; ++i) {
        x = x * 6364136223846793005ULL + 1442695040888963407ULL;
        const double n = (static_cast<double>(x >> 11) * 0x1.0p-53 - 0.5) * 0.004;  // +-2 mrad/s
        tr.samples.push_back({i * 1e-3, Eigen::Quaterniond::Identity(), Eigen::Vector3d(n, -n, n), true});
    }
    auto set = eval::defaultPredictorSet();
    set[1].params.shorten_horizon = false;
    eval::PredictionEvalParams ep;
    ep.horizons_s = {0.04};
    const auto res = eval::evaluatePrediction({&tr}, set, ep);
    CHECK(res[0].rest_jitter_deg == 0.0);
    CHECK(res[1].rest_jitter_deg > 0.0);                            // unshortened velocity jitters
    CHECK(res[3].rest_jitter_deg < 0.05 * res[1].rest_jitter_deg);  // adaptive shortens at rest
    CHECK(res[1].rest_count > 3000);
}

TEST_CASE("tracker addSample returns the filter's status and skips what it rejects", "[tracker]") {
    Tracker t;
    const Eigen::Vector3d w(0, 1.0, 0);
    CHECK(t.addSample(gyroSample(0, w)) == SampleStatus::kFirst);
    CHECK(t.addSample(gyroSample(1, w)) == SampleStatus::kUsed);
    const std::size_t poses = t.history().size();
    CHECK(t.addSample(gyroSample(1, w)) == SampleStatus::kDuplicateTime);
    CHECK(t.addSample(gyroSample(0, w)) == SampleStatus::kTimeBackwards);
    ImuSample bad = gyroSample(2, w);
    bad.gyro_imu.x() = std::nan("");
    CHECK(t.addSample(bad) == SampleStatus::kNonFinite);
    bad = gyroSample(2, w);
    bad.gyro_imu.z() = 2.0 * kMaxGyroRadS;
    CHECK(t.addSample(bad) == SampleStatus::kImplausible);
    CHECK(t.history().size() == poses);  // nothing of a skipped sample reached the history
    CHECK(t.addSample(gyroSample(500, w)) == SampleStatus::kGapReset);
    CHECK(t.history().size() == poses + 1);
    CHECK(t.diagnostics().fusion.rejected_samples == 4);
}
