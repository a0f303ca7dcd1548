#include "tracker/fusion/fusion.hpp"

#include "tracker/math.hpp"

namespace riftlab::tracker {

Fusion::Fusion(const FusionParams& params) : params_(params) {}

void Fusion::setParams(const FusionParams& params) { params_ = params; }

void Fusion::reset() {
    state_ = FusionState{};
    diag_ = FusionDiagnostics{};
    omega_imu_.setZero();
}

void Fusion::update(const ImuSample& s) {
    if (!std::isfinite(s.t_s) || !s.gyro_imu.allFinite() || (state_.initialized && s.t_s <= state_.t_s)) {
        ++diag_.rejected_samples;
        return;
    }
    if (state_.initialized) {
        omega_imu_ = s.gyro_imu - state_.gyro_bias_imu;
        const double dt = s.t_s - state_.t_s;
        state_.world_from_imu = (state_.world_from_imu * quatFromRotationVector(omega_imu_ * dt)).normalized();
    }
    state_.t_s = s.t_s;
    state_.initialized = true;
    ++diag_.samples;
}

}  // namespace riftlab::tracker
