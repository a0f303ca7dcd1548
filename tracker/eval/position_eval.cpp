#include "tracker/eval/position_eval.hpp"

#include <algorithm>

#include "tracker/frames.hpp"

namespace riftlab::tracker::eval {

PositionEvalResult evaluatePosition(const std::string& name, const std::vector<ImuSample>& samples,
                                    const std::vector<std::optional<Eigen::Vector3d>>& gt,
                                    const PositionEvalParams& params) {
    PositionEvalResult r;
    r.name = name;
    Fusion fusion(params.fusion);
    TorsoModel torso(params.torso, params.neck);
    DoubleIntegrator dbl;
    std::optional<Eigen::Vector3d> gt0;
    double last_t = 0.0, t0 = 0.0, next_series = 0.0;
    bool started = false;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (!sampleUsed(fusion.update(samples[i]))) continue;
        const double t = fusion.timeS();
        const Eigen::Quaterniond world_from_head = fusion.worldFromImu() * kHeadFromImu.conjugate();
        const Eigen::Vector3d omega_world = fusion.worldFromImu() * fusion.angularVelocityImu();
        const Eigen::Vector3d a =
            linearAccelerationWorld(fusion.worldFromImu(), samples[i].accel_imu, params.torso.gravity_m_s2);
        const double dt = started ? t - last_t : 0.0;
        if (!started) {
            t0 = t;
            next_series = t;
        }
        torso.update(dt, world_from_head, omega_world, a);
        dbl.update(dt, a);
        started = true;
        last_t = t;
        if (i >= gt.size() || !gt[i]) continue;
        if (!gt0) gt0 = *gt[i];
        const Eigen::Vector3d truth = *gt[i] - *gt0;
        r.double_integration_error_m = (dbl.positionWorld() - truth).norm();
        r.kinematic_error_m = (torso.positionWorld() - truth).norm();
        r.kinematic_max_error_m = std::max(r.kinematic_max_error_m, r.kinematic_error_m);
        r.seconds = t - t0;
        if (t >= next_series) {
            r.t_s.push_back(t - t0);
            r.double_integration_m.push_back(r.double_integration_error_m);
            r.kinematic_m.push_back(r.kinematic_error_m);
            next_series += params.series_period_s;
        }
    }
    return r;
}

}  // namespace riftlab::tracker::eval
