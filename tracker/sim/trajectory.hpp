// A recorded head orientation (`riftlab sim --trajectory`): the CSV `t_s,qw,qx,qy,qz` (world_from_head, world +Y
// up, the DK1 head frame +X right +Y up +Z back), checked, and a C2-smooth curve on SO(3) through it that the
// simulated DK1 (imu_model.hpp) samples at 1 kHz. Pure: the text is parsed from memory, no file IO.
//
// The curve (docs/prediction.md, "Real head motion"): the trace is first resampled by slerp onto a uniform grid
// whose step is the trace's median sample interval (exact for a rotation at constant rate, whatever the jitter),
// then a cumulative cubic B-spline on SO(3) (Kim, Kim and Shin, SIGGRAPH 1995) is laid over the grid points:
// q(t) = c[i-1] exp(B1(u) w[i-1]) exp(B2(u) w[i]) exp(B3(u) w[i+1]), w[j] = log(c[j]^-1 c[j+1]), u = t / step - i.
// It is C2 (so the gyro is C1 and the accelerometer continuous), has no delay (symmetric weights), reproduces a
// constant rate exactly, and smooths: at the grid times the curve is (c[i-1] + 4 c[i] + c[i+1]) / 6, an amplitude
// response of (2 + cos(2 pi f step)) / 3 (17 ms step: 0.998 at 1 Hz, 0.992 at 2 Hz, 0.954 at 5 Hz, 0.827 at
// 10 Hz, 0.488 at 20 Hz, 1/3 at the grid's Nyquist 29.4 Hz); the slerp onto the grid adds at most cos(pi f step)
// where a grid time falls half-way between two samples (0.965 at 5 Hz, 0.86 at 10 Hz). The third derivative
// (angular jerk) is piecewise constant, stepping at the grid times.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"

namespace riftlab::tracker::sim {

struct TrajectorySample {
    double t_s = 0.0;                                                     // s, as in the file
    Eigen::Quaterniond world_from_head = Eigen::Quaterniond::Identity();  // normalised, sign-aligned
    int line = 0;                                                         // 1-based line in the file
};

struct TrajectoryLimits {
    double norm_tolerance = 1e-3;  // |‖q‖ - 1| allowed before the sample is refused
    double max_gap_s = 0.5;        // s, the longest step between two samples
    double min_rate_hz = 30.0;     // Hz, the lowest median sample rate
};

// Parses and checks the CSV text (`name` prefixes the messages). The header must name t_s, qw, qx, qy and qz (in
// any order; other columns are ignored). kParse, naming the line, for: no header, a field that is not a number,
// a non-finite or non-unit quaternion, time that does not increase, a gap over max_gap_s, fewer than 2 samples, a
// median rate under min_rate_hz. Quaternions are normalised and made sign-continuous.
Expected<std::vector<TrajectorySample>> parseTrajectoryCsv(std::string_view text, const std::string& name,
                                                           const TrajectoryLimits& limits = {});

// The C2 curve through a checked trace (see above), with time from its first sample (t = 0 there).
class OrientationSpline {
public:
    // kInvalidArgument for fewer than 2 samples or time that does not increase (parseTrajectoryCsv checks both).
    static Expected<OrientationSpline> fit(const std::vector<TrajectorySample>& samples);

    // world_from_head at t s after the first sample; outside [0, duration] the end segments' polynomials go on.
    Eigen::Quaterniond at(double t_s) const;
    double durationS() const { return duration_s_; }
    double stepS() const {
        return step_s_;
    }  // the grid step: the trace's median sample interval (adjusted so
       // that the grid ends on its last sample)

private:
    double duration_s_ = 0.0, step_s_ = 0.0;
    std::vector<Eigen::Quaterniond> ctrl_;  // grid points c[-1..N], stored from index 0
    std::vector<Eigen::Vector3d> inc_;      // inc_[j] = log(ctrl_[j]^-1 ctrl_[j+1])
};

}  // namespace riftlab::tracker::sim
