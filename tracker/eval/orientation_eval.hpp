// Orientation evaluation: runs the Fusion filter over a recorded sequence in memory and computes the BROAD error
// metric (../shared/data/broad/README.md) in the ENU frame: q_err = q_est * q_gt^-1, total = 2 acos|w|, heading
// = 2 atan|z/w|, inclination = 2 acos sqrt(w^2 + z^2), each an RMSE in degrees over movement samples with ground
// truth; plus the total after removing one constant heading offset (circular mean) for magnetometer-free runs.
// Pure: no file IO (the caller reads the log with riftlab_log).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "tracker/frames.hpp"
#include "tracker/fusion/fusion.hpp"

namespace riftlab::tracker::eval {

struct OrientationErrors {
    double total_deg = 0.0;                  // RMSE of the total error angle, deg
    double heading_deg = 0.0;                // RMSE of the heading part, deg
    double inclination_deg = 0.0;            // RMSE of the inclination part, deg
    double total_heading_aligned_deg = 0.0;  // RMSE of the total after removing the mean heading offset, deg
    double heading_offset_deg = 0.0;         // that removed offset (circular mean of the heading error), deg
    long samples = 0;                        // movement samples with ground truth that were scored
};

// Which drift corrections run (the paper's Fig. 7): gyro only, + tilt, + tilt and yaw.
enum class Correction { kNone, kTilt, kTiltYaw };

// `base` with the corrections of `c` switched on or off (kNone also turns off the on-line bias estimate).
FusionParams paramsForCorrection(Correction c, FusionParams base = {});

// Errors from per-sample q_err = q_est_enu * q_gt_enu^-1 (ENU, z up).
OrientationErrors orientationErrorsFromErrorQuats(const std::vector<Eigen::Quaterniond>& q_err_enu);

// Error quaternion of one sample: estimate world_from_imu (riftlab world) against ground truth gt_from_imu.
inline Eigen::Quaterniond errorQuatEnu(const Eigen::Quaterniond& world_from_imu, const Eigen::Quaterniond& gt_from_imu,
                                       const Eigen::Quaterniond& enu_from_gt) {
    return (enuFromWorld() * world_from_imu) * (enu_from_gt * gt_from_imu).conjugate();
}

struct OrientationRun {
    OrientationErrors errors;
    FusionDiagnostics diagnostics;
};

// Runs a fresh Fusion(params) over `records` (each with .sample (ImuSample), .gt_orientation
// (std::optional<Eigen::Quaterniond>) and .movement (bool), e.g. riftlab_log's LogRecord) and scores it.
// enu_from_gt: identity for ENU ground truth (BROAD), enuFromWorld() for ground truth in riftlab's world frame.
template <typename Records>
OrientationRun runOrientationEval(const Records& records, const FusionParams& params,
                                  const Eigen::Quaterniond& enu_from_gt = Eigen::Quaterniond::Identity()) {
    Fusion fusion(params);
    std::vector<Eigen::Quaterniond> q_err;
    q_err.reserve(records.size());
    for (const auto& r : records) {
        fusion.update(r.sample);
        if (r.movement && r.gt_orientation && fusion.initialized()) {
            q_err.push_back(errorQuatEnu(fusion.worldFromImu(), *r.gt_orientation, enu_from_gt));
        }
    }
    return OrientationRun{orientationErrorsFromErrorQuats(q_err), fusion.diagnostics()};
}

// Mean of per-file errors (the BROAD benchmark figure); samples are summed.
OrientationErrors meanErrors(const std::vector<OrientationErrors>& per_file);

}  // namespace riftlab::tracker::eval
