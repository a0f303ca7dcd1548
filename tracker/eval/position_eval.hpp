// Position evaluation (paper sec. 8, Fig. 11): the centre-eye position from plain double integration of the
// gravity-free acceleration versus the seated kinematic (torso) model, both compared with the ground truth of a
// simulated log. Orientation from the filter's own estimate. Frames: world (+Y up). Units: s, m.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "tracker/body/torso_model.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/imu_sample.hpp"

namespace riftlab::tracker::eval {

struct PositionEvalParams {
    FusionParams fusion;            // the orientation filter run over the samples
    TorsoParams torso;              // kinematic model (enabled is ignored: always run)
    NeckModelParams neck;           // neck geometry used by the kinematic model
    double series_period_s = 0.05;  // s, spacing of the error series (plots)
};

struct PositionEvalResult {
    std::string name;
    double seconds = 0.0;                     // s, length of the evaluated log
    double double_integration_error_m = 0.0;  // m, |p_est - p_true| at the last sample with ground truth
    double kinematic_error_m = 0.0;           // m, the same for the torso model
    double kinematic_max_error_m = 0.0;       // m, largest kinematic error along the way
    std::vector<double> t_s, double_integration_m, kinematic_m;  // error series every series_period_s
};

// samples and gt_position_m index-aligned; the truth is the centre eye relative to its start (the first valid value
// is subtracted). Samples without ground truth are integrated but not scored.
PositionEvalResult evaluatePosition(const std::string& name, const std::vector<ImuSample>& samples,
                                    const std::vector<std::optional<Eigen::Vector3d>>& gt_position_m,
                                    const PositionEvalParams& params);

}  // namespace riftlab::tracker::eval
