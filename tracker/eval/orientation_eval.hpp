// Orientation evaluation: runs the Fusion filter over a recorded sequence in memory and computes the BROAD error
// metric (../shared/data/broad/README.md) in the ENU frame: q_err = q_est * q_gt^-1, total = 2 acos|w|, heading
// = 2 atan|z/w|, inclination = 2 acos sqrt(w^2 + z^2), each an RMSE in degrees over movement samples with ground
// truth; plus the total after removing one constant heading offset for magnetometer-free runs, the offset fitted
// (circular mean) on the first 10 s of the recording, not on the scored samples (which would hide drift and a wrong
// north).
// Pure: no file IO (the caller reads the log with riftlab_log).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "tracker/frames.hpp"
#include "tracker/fusion/display_orientation.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/units.hpp"

namespace riftlab::tracker::eval {

struct OrientationErrors {
    double total_deg = 0.0;                  // RMSE of the total error angle, deg
    double heading_deg = 0.0;                // RMSE of the heading part, deg
    double inclination_deg = 0.0;            // RMSE of the inclination part, deg
    double total_heading_aligned_deg = 0.0;  // RMSE of the total after removing the fitted heading offset, deg
    double heading_offset_deg = 0.0;         // that removed offset (circular mean of the fit samples' heading error)
    long samples = 0;                        // movement samples with ground truth that were scored
};

// Which drift corrections run (the paper's Fig. 7): gyro only, + tilt, + tilt and yaw.
enum class Correction { kNone, kTilt, kTiltYaw };

// `base` with the corrections of `c` switched on or off (kNone also turns off the on-line bias estimate).
FusionParams paramsForCorrection(Correction c, FusionParams base = {});

// Errors from per-sample q_err = q_est_enu * q_gt_enu^-1 (ENU, z up). The heading offset of the aligned total is
// fitted on offset_fit_enu (e.g. the first 10 s), or on q_err_enu itself when that is null or empty.
OrientationErrors orientationErrorsFromErrorQuats(const std::vector<Eigen::Quaterniond>& q_err_enu,
                                                  const std::vector<Eigen::Quaterniond>* offset_fit_enu = nullptr);

// Error quaternion of one sample: estimate world_from_imu (riftlab world) against ground truth gt_from_imu.
inline Eigen::Quaterniond errorQuatEnu(const Eigen::Quaterniond& world_from_imu, const Eigen::Quaterniond& gt_from_imu,
                                       const Eigen::Quaterniond& enu_from_gt) {
    return (enuFromWorld() * world_from_imu) * (enu_from_gt * gt_from_imu).conjugate();
}

// The total error angle of each error quaternion after removing one heading offset, the circular mean of the heading
// error of `fit` (of q_err itself when fit is empty), deg: the alignment of OrientationErrors::total_heading_aligned.
std::vector<float> headingAlignedAnglesDeg(const std::vector<Eigen::Quaterniond>& q_err_enu,
                                           const std::vector<Eigen::Quaterniond>& fit_enu);

// Per scored sample, over time (for plots): the absolute error (the filter's estimate against the truth, the
// total angle as total_deg scores it) and the displayed error (what the wearer sees: the display orientation,
// DisplayOrientation driven by the filter as the tracker drives it, against the truth, heading aligned as
// total_heading_aligned_deg is: one offset, the circular mean of its heading error over the first align_fit_s).
struct OrientationSeries {
    std::vector<double> t_s;              // s since the log's first sample
    std::vector<float> absolute_err_deg;  // deg
    std::vector<float> display_err_deg;   // deg, heading aligned
};

struct OrientationRun {
    OrientationErrors errors;
    FusionDiagnostics diagnostics;
    OrientationSeries series;  // filled only when asked for (runOrientationEval's series argument)
};

// Runs a fresh Fusion(params) over `records` (each with .sample (ImuSample), .gt_orientation
// (std::optional<Eigen::Quaterniond>) and .movement (bool), e.g. riftlab_log's LogRecord) and scores it.
// enu_from_gt: identity for ENU ground truth (BROAD), enuFromWorld() for ground truth in riftlab's world frame.
// align_fit_s: the heading offset of the aligned total is fitted on the samples with ground truth (movement or not)
// of the first align_fit_s seconds after the first sample. skip_start_s: movement samples of the first
// skip_start_s seconds after the log's first sample are not scored (the filter's start-up, e.g. its search for
// north; the filter still runs over them).
// series: also record the OrientationSeries (the display runs with `display`).
template <typename Records>
OrientationRun runOrientationEval(const Records& records, const FusionParams& params,
                                  const Eigen::Quaterniond& enu_from_gt = Eigen::Quaterniond::Identity(),
                                  double align_fit_s = 10.0, double skip_start_s = 0.0, bool series = false,
                                  const DisplayParams& display = {}) {
    Fusion fusion(params);
    DisplayOrientation shown(display);
    std::vector<Eigen::Quaterniond> q_err, fit, d_err, d_fit;
    OrientationSeries ser;
    q_err.reserve(records.size());
    double t0 = 0.0, t_first = 0.0;
    bool first = true;
    for (const auto& r : records) {
        if (first) t_first = r.sample.t_s;
        first = false;
        const long before = fusion.diagnostics().samples;
        fusion.update(r.sample);
        if (series && fusion.diagnostics().samples != before) {
            const FusionDiagnostics& d = fusion.diagnostics();
            shown.update(d.dt_s, fusion.angularVelocityImu(), fusion.worldFromImu(), d.yaw_north_rad, d.reacquiring);
        }
        if (!fusion.initialized() || !r.gt_orientation) continue;
        if (fit.empty() && q_err.empty()) t0 = fusion.timeS();
        const Eigen::Quaterniond e = errorQuatEnu(fusion.worldFromImu(), *r.gt_orientation, enu_from_gt);
        const bool fitting = fusion.timeS() - t0 < align_fit_s;
        if (fitting && e.coeffs().allFinite()) fit.push_back(e);
        Eigen::Quaterniond de = Eigen::Quaterniond::Identity();
        if (series) {
            de = errorQuatEnu(shown.worldFromImu(), *r.gt_orientation, enu_from_gt);
            if (fitting && de.coeffs().allFinite()) d_fit.push_back(de);
        }
        if (r.movement && r.sample.t_s - t_first >= skip_start_s) {
            q_err.push_back(e);
            if (series) {
                ser.t_s.push_back(r.sample.t_s - t_first);
                d_err.push_back(de);
            }
        }
    }
    OrientationRun run{orientationErrorsFromErrorQuats(q_err, &fit), fusion.diagnostics(), {}};
    if (series) {
        ser.absolute_err_deg.reserve(q_err.size());
        for (const Eigen::Quaterniond& q : q_err) {
            ser.absolute_err_deg.push_back(
                static_cast<float>(2.0 * std::acos(std::min(1.0, std::abs(q.w()))) * kRadToDeg));
        }
        ser.display_err_deg = headingAlignedAnglesDeg(d_err, d_fit);
        run.series = std::move(ser);
    }
    return run;
}

// Mean of per-file errors (the BROAD benchmark figure); samples are summed.
OrientationErrors meanErrors(const std::vector<OrientationErrors>& per_file);

}  // namespace riftlab::tracker::eval
