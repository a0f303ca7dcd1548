// The BROAD error metric: total / heading / inclination RMSE and the heading-aligned total.
#include <catch2/catch.hpp>

#include "tracker/eval/orientation_eval.hpp"
#include "tracker/math.hpp"

using namespace riftlab;
using namespace riftlab::tracker;

TEST_CASE("the metric splits heading (about ENU z) and inclination", "[eval]") {
    const double a = 3.0 * kDegToRad;
    std::vector<Eigen::Quaterniond> heading_only(10, quatFromAxisAngle(Eigen::Vector3d::UnitZ(), a));
    auto e = eval::orientationErrorsFromErrorQuats(heading_only);
    CHECK(e.total_deg == Approx(3.0));
    CHECK(e.heading_deg == Approx(3.0));
    CHECK(e.inclination_deg == Approx(0.0).margin(1e-4));
    CHECK(e.total_heading_aligned_deg == Approx(0.0).margin(1e-4));
    CHECK(e.heading_offset_deg == Approx(3.0));
    CHECK(e.samples == 10);

    std::vector<Eigen::Quaterniond> tilt_only{quatFromAxisAngle(Eigen::Vector3d::UnitX(), a),
                                              quatFromAxisAngle(Eigen::Vector3d::UnitY(), -2.0 * a)};
    e = eval::orientationErrorsFromErrorQuats(tilt_only);
    CHECK(e.inclination_deg == Approx(std::sqrt((9.0 + 36.0) / 2.0)));
    CHECK(e.heading_deg == Approx(0.0).margin(1e-4));
}

TEST_CASE("runOrientationEval scores movement samples with ground truth only", "[eval]") {
    struct Rec {
        ImuSample sample;
        std::optional<Eigen::Quaterniond> gt_orientation;
        bool movement = true;
    };
    std::vector<Rec> recs;
    for (int i = 0; i < 100; ++i) {
        Rec r;
        r.sample.t_s = i * 0.01;
        r.sample.accel_imu = Eigen::Vector3d(0, 0, kStandardGravity);  // imu z up: ENU identity
        r.sample.mag_valid = false;
        // Ground truth in ENU: the imu's z axis is up, so the estimate equals the truth up to heading.
        r.gt_orientation = Eigen::Quaterniond::Identity();
        if (i % 10 == 0) r.gt_orientation.reset();  // NaN gap
        r.movement = i >= 50;
        recs.push_back(r);
    }
    FusionParams p;
    p.mag_enabled = false;
    const auto run = eval::runOrientationEval(recs, p);
    CHECK(run.errors.samples == 45);
    CHECK(run.errors.inclination_deg < 1e-6);
    CHECK(run.errors.total_heading_aligned_deg < 1e-6);
}

TEST_CASE("paramsForCorrection switches the corrections of Fig. 7", "[eval]") {
    const auto none = eval::paramsForCorrection(eval::Correction::kNone);
    CHECK_FALSE(none.tilt_enabled);
    CHECK_FALSE(none.mag_enabled);
    CHECK_FALSE(none.rest_bias_enabled);
    const auto tilt = eval::paramsForCorrection(eval::Correction::kTilt);
    CHECK(tilt.tilt_enabled);
    CHECK_FALSE(tilt.mag_enabled);
    CHECK(eval::paramsForCorrection(eval::Correction::kTiltYaw).mag_enabled);
}
