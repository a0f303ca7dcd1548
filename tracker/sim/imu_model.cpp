#include "tracker/sim/imu_model.hpp"

#include <cmath>

#include "tracker/frames.hpp"
#include "tracker/math.hpp"
#include "tracker/units.hpp"

namespace riftlab::tracker::sim {

double quantizeDk1(double value) {
    if (!std::isfinite(value)) return value;
    constexpr std::int64_t kRange = std::int64_t{1} << 21;  // 21-bit two's complement
    constexpr std::int64_t kHalf = kRange / 2;
    std::int64_t counts = std::llround(value * 1e4);
    counts = ((counts + kHalf) % kRange + kRange) % kRange - kHalf;
    return static_cast<double>(counts) * 1e-4;
}

namespace {

Eigen::Matrix3d drawErrorMatrix(Rng& rng, double scale, double cross) {
    Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) k(i, j) += i == j ? rng.uniform(-scale, scale) : rng.uniform(-cross, cross);
    }
    return k;
}

Eigen::Vector3d drawVector(Rng& rng, double half_range) {
    return {rng.uniform(-half_range, half_range), rng.uniform(-half_range, half_range),
            rng.uniform(-half_range, half_range)};
}

Eigen::Vector3d gaussianVector(Rng& rng, double sigma) {
    const double x = rng.gaussian(sigma), y = rng.gaussian(sigma), z = rng.gaussian(sigma);
    return {x, y, z};
}

Eigen::Vector3d quantizeVec(const Eigen::Vector3d& v) {
    return {quantizeDk1(v.x()), quantizeDk1(v.y()), quantizeDk1(v.z())};
}

}  // namespace

SimulatedImu::SimulatedImu(HeadMotion motion, const ImuModelParams& params, std::uint64_t seed)
    : motion_(std::move(motion)), params_(params), rng_(seed) {
    if (motion_.magnet_time_s >= 0.0) {  // the scenario carries a magnet past the head
        params_.mag.magnet_enabled = true;
        params_.mag.magnet_time_s = motion_.magnet_time_s;
    }
    // Always draw in the same order so a seed gives the same errors whatever is enabled.
    const Eigen::Matrix3d gk = drawErrorMatrix(rng_, params_.gyro.scale_error, params_.gyro.cross_axis);
    const Eigen::Vector3d gb = drawVector(rng_, params_.gyro.bias_rad_s);
    const Eigen::Vector3d gt = drawVector(rng_, params_.gyro.bias_tempco_rad_s_c);
    const Eigen::Matrix3d ak = drawErrorMatrix(rng_, params_.accel.scale_error, params_.accel.cross_axis);
    const Eigen::Vector3d ab = drawVector(rng_, params_.accel.bias_m_s2);
    Eigen::Matrix3d si = drawErrorMatrix(rng_, params_.mag.soft_iron, params_.mag.soft_iron);
    si = 0.5 * (si + si.transpose()).eval();  // soft iron is symmetric
    if (params_.errors_enabled) {
        gyro_k_ = gk;
        gyro_bias_ = gb;
        gyro_tempco_ = gt;
        accel_k_ = ak;
        accel_bias_ = ab;
        soft_iron_ = si;
    }
    q_prev_ = motion_.worldFromHead(0.0);
}

Eigen::Vector3d SimulatedImu::magWorld(double t) const {
    const auto& m = params_.mag;
    const double inc = m.inclination_deg * kDegToRad, dec = m.declination_deg * kDegToRad;
    // Horizontal part toward magnetic north: world north is -Z, rotated east (+X) by the declination
    // (so world -Z is true north); vertical part down (-Y) in the northern hemisphere.
    const Eigen::Vector3d north(std::sin(dec), 0.0, -std::cos(dec));
    Eigen::Vector3d f = m.earth_field_gauss * (std::cos(inc) * north - std::sin(inc) * kUpWorld);
    f += m.indoor_field_world;
    if (m.magnet_enabled && m.magnet_duration_s > 0.0) {
        const double x = (t - m.magnet_time_s) / m.magnet_duration_s;
        f += m.magnet_field_world * std::exp(-0.5 * x * x);
    }
    return f;
}

ImuSample SimulatedImu::next() {
    ++index_;
    const double t = static_cast<double>(index_) / params_.rate_hz;  // from the index: no accumulated rounding
    const double dt = 1.0 / params_.rate_hz;
    const bool err = params_.errors_enabled;

    truth_ = motion_.truth(t);
    const Eigen::Quaterniond world_from_imu = truth_.world_from_head * kHeadFromImu;  // head_from_imu
    const Eigen::Quaterniond imu_from_world = world_from_imu.conjugate();

    // The mean rate over the interval, so integrating the ideal gyro with the filter's step reproduces the truth.
    const Eigen::Quaterniond q_now_imu = world_from_imu;
    omega_true_ = kHeadFromImu * (rotationVectorFromQuat(q_prev_.conjugate() * q_now_imu) / dt);
    const Eigen::Vector3d omega_imu = kHeadFromImu.inverse() * omega_true_;
    q_prev_ = q_now_imu;

    const double temp_c =
        params_.temperature_start_c + params_.temperature_rise_c * (1.0 - std::exp(-t / params_.temperature_tau_s));

    ImuSample s;
    s.t_s = t;
    s.temperature_c = std::round(temp_c * 100.0) / 100.0;  // the report carries 0.01 deg C

    // Noise is always drawn (same stream whatever is enabled), then scaled by the switch.
    const double gsig = params_.gyro.noise_density_rad_s_rthz * std::sqrt(params_.gyro.bandwidth_hz);
    const double asig = params_.accel.noise_density_m_s2_rthz * std::sqrt(params_.accel.bandwidth_hz);
    const Eigen::Vector3d gn = gaussianVector(rng_, gsig);
    const Eigen::Vector3d an = gaussianVector(rng_, asig);
    const Eigen::Vector3d mn = gaussianVector(rng_, params_.mag.noise_gauss);

    gyro_bias_now_ = gyro_bias_ + gyro_tempco_ * (temp_c - 25.0);
    Eigen::Vector3d gyro = gyro_k_ * omega_imu + gyro_bias_now_ + (err ? gn : Eigen::Vector3d::Zero());

    const Eigen::Vector3d specific_world = motion_.linearAccelerationWorld(t) + params_.accel.gravity_m_s2 * kUpWorld;
    Eigen::Vector3d accel =
        accel_k_ * (imu_from_world * specific_world) + accel_bias_ + (err ? an : Eigen::Vector3d::Zero());

    // The HMC5983 updates at 220 Hz; the DK1 repeats the last reading in between.
    const std::int64_t tick = static_cast<std::int64_t>(std::floor(t * params_.mag.rate_hz));
    if (tick != mag_tick_) {
        mag_tick_ = tick;
        const Eigen::Vector3d hard = err ? params_.mag.hard_iron_imu : Eigen::Vector3d::Zero();
        mag_held_ = soft_iron_ * (imu_from_world * magWorld(t)) + hard + (err ? mn : Eigen::Vector3d::Zero());
        if (params_.quantize) mag_held_ = quantizeVec(mag_held_);
    }

    if (params_.quantize) {
        gyro = quantizeVec(gyro);
        accel = quantizeVec(accel);
    }
    s.gyro_imu = gyro;
    s.accel_imu = accel;
    s.mag_imu = mag_held_;
    s.mag_valid = true;
    return s;
}

}  // namespace riftlab::tracker::sim
