// `eval stability` against the truth (tracker/eval/stability_eval.hpp): properties of the measurement, not
// accuracy figures of today's filter: ideal sensors give a display within tenths of a degree of the truth;
// a constant heading of the view is free (aligned once at 0.5 s), a tilt or a drifting heading is not; apparent
// world motion is compared with the bound of the TRUE head speed, so a world drifting faster than the bound, a
// loosened display bound and a wrong gyro bias are all caught.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "tracker/eval/stability_eval.hpp"
#include "tracker/frames.hpp"
#include "tracker/math.hpp"
#include "tracker/sim/imu_model.hpp"
#include "tracker/units.hpp"

using namespace riftlab;
using namespace riftlab::tracker;

namespace {

struct SimRun {
    std::vector<ImuSample> samples;
    std::vector<Eigen::Quaterniond> truth;  // world_from_head
};

// A simulated head (DK1 errors, or ideal sensors) with its truth, times from 0 as the replay feeds them. Samples in
// [gap_from_s, gap_from_s + gap_s) are left out (an unplug and replug).
SimRun simulate(const std::string& scenario, double seconds, std::uint64_t seed, bool ideal,
                std::optional<double> start_heading_deg = std::nullopt, double gap_from_s = -1.0, double gap_s = 0.0) {
    std::optional<double> heading;
    if (start_heading_deg) heading = -*start_heading_deg * kDegToRad;
    auto motion = sim::makeScenario(scenario, seconds, seed, heading);
    REQUIRE(motion.ok());
    sim::ImuModelParams p;
    p.errors_enabled = !ideal;
    sim::SimulatedImu imu(std::move(*motion), p, seed);
    SimRun r;
    const long n = std::lround(seconds / imu.periodS());
    double t_first = 0.0;
    for (long i = 0; i < n; ++i) {
        ImuSample s = imu.next();
        if (i == 0) t_first = s.t_s;
        s.t_s -= t_first;
        if (s.t_s >= gap_from_s && s.t_s < gap_from_s + gap_s) continue;
        r.samples.push_back(s);
        r.truth.push_back(imu.truth().world_from_head);
    }
    return r;
}

const eval::TruthCheck& truthOf(const eval::StabilityResult& r) {
    REQUIRE(r.truth.has_value());
    return *r.truth;
}

// The bound loosened 10-60x (the example): corrections as fast as 30 deg/s.
TrackerParams loosened() {
    TrackerParams p;
    p.display.correction_max_deg_s = 30.0;
    p.display.correction_still_deg_s = 10.0;
    p.display.correction_speed_fraction = 0.5;
    return p;
}

}  // namespace

TEST_CASE("stability eval: with ideal sensors the display is within tenths of a degree of the truth",
          "[eval][stability]") {
    for (const char* scenario : {"look_around", "fast_back_and_forth"}) {
        const SimRun run = simulate(scenario, 20.0, 3, true, 150.0);
        const eval::StabilityResult r = eval::evaluateStability(scenario, run.samples, run.truth, TrackerParams{});
        const eval::TruthCheck& t = truthOf(r);
        INFO(scenario << ": mean " << t.mean_err_deg << " p99 " << t.p99_err_deg << " max " << t.max_err_deg
                      << " deg, heading aligned by " << t.align_heading_deg << " deg");
        CHECK(t.samples == static_cast<long>(run.samples.size()));
        // Tenths of a degree from the filter (tilt pulled by the head's linear acceleration, the start-up); a frame
        // mix-up (truth conjugated, imu for head, ENU for world) gives tens of degrees on a moving head.
        CHECK(t.mean_err_deg < 0.3);
        CHECK(t.p99_err_deg < 1.5);
        CHECK(t.time_to_within_s.has_value());
        CHECK(*t.time_to_within_s < 1.0);
        CHECK(t.align_at_s == Approx(0.5).margin(2e-3));
        CHECK(t.windows > 0);
        CHECK(t.windows_over_margin == 0);
    }
}

TEST_CASE("stability eval: a constant heading of the view is free, a tilt or a drifting heading is not",
          "[eval][stability]") {
    const SimRun run = simulate("look_around", 20.0, 2, true, 40.0);
    const eval::StabilityResult base = eval::evaluateStability("base", run.samples, run.truth, TrackerParams{});
    const double base_mean = truthOf(base).mean_err_deg;

    // The truth turned by 70 deg about up: the same errors, the heading taken out at 0.5 s.
    std::vector<Eigen::Quaterniond> turned = run.truth;
    for (auto& q : turned) q = quatFromAxisAngle(kUpWorld, 70.0 * kDegToRad) * q;
    const eval::TruthCheck t_turned = truthOf(eval::evaluateStability("turned", run.samples, turned, TrackerParams{}));
    CHECK(t_turned.mean_err_deg == Approx(base_mean).margin(1e-6));
    CHECK(std::remainder(t_turned.align_heading_deg - truthOf(base).align_heading_deg, 360.0) ==
          Approx(70.0).margin(1e-6));

    // Tilted by 5 deg about world X: not a heading, so it stays (about 5 deg: R takes out only the twist about up).
    std::vector<Eigen::Quaterniond> tilted = run.truth;
    for (auto& q : tilted) q = quatFromAxisAngle(Eigen::Vector3d::UnitX(), 5.0 * kDegToRad) * q;
    const eval::TruthCheck t_tilted = truthOf(eval::evaluateStability("tilted", run.samples, tilted, TrackerParams{}));
    CHECK(t_tilted.mean_err_deg == Approx(5.0).margin(0.2));
    CHECK_FALSE(t_tilted.time_to_within_s.has_value());  // never within 1 deg: reported as never

    // A heading drifting at 0.1 deg/s after the alignment: 2 deg at 20 s, 1 deg from 10.5 s on.
    std::vector<Eigen::Quaterniond> drifting = run.truth;
    for (std::size_t i = 0; i < drifting.size(); ++i) {
        const double t = run.samples[i].t_s;
        drifting[i] = quatFromAxisAngle(kUpWorld, 0.1 * kDegToRad * std::max(0.0, t - 0.5)) * drifting[i];
    }
    eval::StabilityParams sp;
    sp.after_s = 10.0;
    const eval::TruthCheck t_drift =
        truthOf(eval::evaluateStability("drifting", run.samples, drifting, TrackerParams{}, sp));
    // (plus the display's own error on these sensors, a few tenths)
    CHECK(t_drift.mean_err_after_deg == Approx(0.1 * (15.0 - 0.5)).margin(0.3));
    CHECK_FALSE(t_drift.time_to_within_s.has_value());
}

TEST_CASE("stability eval: apparent world motion is judged against the bound of the true head speed",
          "[eval][stability]") {
    // The head pans at 0.3 or 2 deg/s while the sensors read rest (a slow pan taken for rest): the view stays, so
    // the world turns with the head at that speed. The bound of the true speed is 0.5 + 5 % of it (DisplayParams
    // defaults): 0.3 deg/s is within it, 2 deg/s over it in every window, and the motion measured is that speed.
    const SimRun run = simulate("rest", 10.0, 1, true, 0.0);
    for (const double rate_deg_s : {0.3, 2.0}) {
        std::vector<Eigen::Quaterniond> truth = run.truth;
        for (std::size_t i = 0; i < truth.size(); ++i) {
            truth[i] = quatFromAxisAngle(kUpWorld, rate_deg_s * kDegToRad * run.samples[i].t_s) * truth[i];
        }
        const eval::TruthCheck t = truthOf(eval::evaluateStability("rest", run.samples, truth, TrackerParams{}));
        INFO(rate_deg_s << " deg/s: motion max " << t.world_motion_max_deg_s << ", bound there "
                        << t.world_motion_bound_at_max_deg_s << ", over " << t.windows_over_bound << " of "
                        << t.windows);
        REQUIRE(t.windows > 9000);
        CHECK(t.world_motion_bound_at_max_deg_s == Approx(0.5 + 0.05 * rate_deg_s).margin(0.02));
        if (rate_deg_s < 0.5) {
            CHECK(t.windows_over_bound == 0);
            CHECK(t.world_motion_max_deg_s == Approx(rate_deg_s).margin(0.05));
        } else {
            CHECK(t.windows_over_bound == t.windows);
            CHECK(t.windows_over_margin == t.windows);
            CHECK(t.world_motion_p99_deg_s == Approx(rate_deg_s).margin(0.05));
        }
    }
}

TEST_CASE("stability eval: a loosened display bound shows as world motion over the bound", "[eval][stability]") {
    // After 2 s without samples while the head turns (an unplug), the view must be brought back to the truth: at
    // the default bound it is, with the bound loosened the correction is seen. The limiter's self-check, which
    // compares the limiter with its own (loosened) bound, sees nothing.
    const SimRun run = simulate("look_around", 30.0, 1, false, 100.0, 8.0, 2.0);
    const eval::StabilityResult def = eval::evaluateStability("default", run.samples, run.truth, TrackerParams{});
    const eval::StabilityResult loose = eval::evaluateStability("loosened", run.samples, run.truth, loosened());
    INFO("default: over " << truthOf(def).windows_over_bound << " max " << truthOf(def).world_motion_max_deg_s
                          << "; loosened: over " << truthOf(loose).windows_over_bound << " (+0.5: "
                          << truthOf(loose).windows_over_margin << ") max " << truthOf(loose).world_motion_max_deg_s
                          << " deg/s, limiter over " << loose.limiter.windows_over_bound);
    CHECK(truthOf(loose).windows_over_margin > 0);
    CHECK(truthOf(loose).windows_over_margin > truthOf(def).windows_over_margin);
    CHECK(loose.limiter.windows_over_bound == 0);
    CHECK(truthOf(def).windows_skipped > 0);  // the windows across the gap are not scored
    // At the defaults nothing after the gap is over the bound + 0.5 deg/s: the re-acquisition is the reconnect's
    // sample alone (the windows with it start in the gap), and the corrections leave the gyro's share of the bound.
    CHECK(truthOf(def).windows_over_margin == 0);
    // A re-acquisition over 20 ms after it lets the restarted tilt average and the 1/n heading reach the view
    // unbounded, in windows that start after the gap.
    TrackerParams long_reacquire;
    long_reacquire.fusion.gap_reacquire_s = 0.02;
    const eval::StabilityResult lr = eval::evaluateStability("20 ms", run.samples, run.truth, long_reacquire);
    INFO("re-acquisition 20 ms: over +0.5 " << truthOf(lr).windows_over_margin << ", max "
                                            << truthOf(lr).world_motion_max_deg_s);
    CHECK(truthOf(lr).windows_over_margin > 0);
}

TEST_CASE("stability eval: the gyro's share of the bound keeps fast turns within it", "[eval][stability]") {
    // Fast turns with the DK1's default errors: the display integrates the gyro, whose scale and cross-axis error
    // turns the shown world by a fraction of the speed; corrections at the full bound on top of it go over.
    const SimRun run = simulate("fast_back_and_forth", 60.0, 2, false);
    TrackerParams no_margin;
    no_margin.display.correction_gyro_margin = 0.0;
    const eval::TruthCheck def = truthOf(eval::evaluateStability("default", run.samples, run.truth, TrackerParams{}));
    const eval::TruthCheck none = truthOf(eval::evaluateStability("no margin", run.samples, run.truth, no_margin));
    INFO("default: over +0.5 " << def.windows_over_margin << " max " << def.world_motion_max_deg_s
                               << "; no margin: over +0.5 " << none.windows_over_margin << " max "
                               << none.world_motion_max_deg_s);
    CHECK(none.windows_over_margin > 0);
    CHECK(def.windows_over_margin == 0);
    CHECK(def.mean_err_after_deg <= none.mean_err_after_deg + 0.05);  // the slower corrections cost no accuracy
}

TEST_CASE("stability eval: a wrong gyro bias raises the display error", "[eval][stability]") {
    // Ideal sensors, and a calibration that subtracts 1 deg/s about up that is not there.
    const SimRun run = simulate("look_around", 20.0, 4, true, 60.0);
    const eval::TruthCheck right = truthOf(eval::evaluateStability("right", run.samples, run.truth, TrackerParams{}));
    TrackerParams wrong;
    wrong.fusion.gyro_calibration.bias_imu = Eigen::Vector3d(0.0, 1.0 * kDegToRad, 0.0);
    const eval::TruthCheck bad = truthOf(eval::evaluateStability("wrong", run.samples, run.truth, wrong));
    INFO("right bias: mean " << right.mean_err_deg << " deg; wrong: " << bad.mean_err_deg << " deg");
    CHECK(right.mean_err_deg < 0.3);
    CHECK(bad.mean_err_deg > 0.5);
    CHECK(bad.mean_err_deg > 10.0 * right.mean_err_deg);
}

TEST_CASE("stability eval: pooled over the samples, the worst input, never-within counts as never",
          "[eval][stability]") {
    const SimRun a = simulate("look_around", 40.0, 5, true, 0.0);
    std::vector<Eigen::Quaterniond> tilted = a.truth;
    for (auto& q : tilted) q = quatFromAxisAngle(Eigen::Vector3d::UnitZ(), 3.0 * kDegToRad) * q;
    const eval::StabilityResult ra = eval::evaluateStability("a", a.samples, a.truth, TrackerParams{});
    const eval::StabilityResult rb = eval::evaluateStability("b", a.samples, tilted, TrackerParams{});
    const eval::StabilityResult none = eval::evaluateStability("no truth", a.samples, {}, TrackerParams{});
    CHECK_FALSE(none.truth.has_value());
    const eval::StabilityResult p = eval::poolStability({ra, rb, none});
    const eval::TruthCheck& t = truthOf(p);
    CHECK(t.samples == truthOf(ra).samples + truthOf(rb).samples);
    CHECK(t.mean_err_deg == Approx((truthOf(ra).sum_err_deg + truthOf(rb).sum_err_deg) / double(t.samples)));
    CHECK(t.mean_err_after_deg == Approx(0.5 * (truthOf(ra).mean_err_after_deg + truthOf(rb).mean_err_after_deg)));
    CHECK(t.max_file_mean_err_after_deg == Approx(truthOf(rb).mean_err_after_deg));
    CHECK(t.max_file_mean_err_after_deg == Approx(3.0).margin(0.2));
    CHECK_FALSE(t.time_to_within_s.has_value());  // b never gets within 1 deg
    CHECK(truthOf(eval::poolStability({ra})).time_to_within_s == truthOf(ra).time_to_within_s);
    CHECK(p.samples == ra.samples + rb.samples + none.samples);
}
