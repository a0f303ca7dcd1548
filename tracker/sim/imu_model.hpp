// Simulated DK1 sensors (MPU-6000 gyro + accelerometer, HMC5983 magnetometer) on a simulated head, as a
// SampleGenerator at 1 kHz. Frames: imu = head on the DK1 (frames.hpp); fields given in the world frame.
// Units: rad/s, m/s^2, gauss, deg C. Datasheet figures used for the defaults are cited per field (MPU-6000
// Product Specification rev. 3.4, HMC5983 data sheet rev. E); the residual errors after the factory calibration
// are riftlab's assumptions, well inside those tolerances. Deterministic for a seed.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "tracker/sim/head_motion.hpp"
#include "tracker/sim/random.hpp"
#include "tracker/sim/sample_generator.hpp"

namespace riftlab::tracker::sim {

// Gyro error model of paper eq. (3): omega~ = (I + S + M) omega + b(T) + n, quantised.
struct GyroModelParams {
    double scale_error = 0.003;           // fraction, each axis uniform in +-this (MPU-6000: +-3 % initial)
    double cross_axis = 0.002;            // fraction, each off-diagonal term uniform in +-this (MPU-6000: +-2 %)
    double bias_rad_s = 0.005;            // rad/s, each axis uniform in +-this at 25 C (MPU-6000 ZRO +-20 deg/s before
                                          // calibration; residual after it assumed 0.29 deg/s).
    double bias_tempco_rad_s_c = 0.0003;  // rad/s per deg C, each axis +-this (MPU-6000: +-20 deg/s over
                                          // -40..85 C, i.e. up to 0.16 deg/s/C).
    double noise_density_rad_s_rthz = 8.7e-5;  // rad/s/sqrt(Hz) (MPU-6000 rate noise density 0.005 deg/s/rtHz)
    double bandwidth_hz = 256.0;               // Hz, the DK1 firmware's DLPF setting (noise sigma = density * sqrt(bw))
};

struct AccelModelParams {
    double scale_error = 0.005;  // fraction, +-this per axis (MPU-6000: +-3 % initial)
    double cross_axis = 0.002;   // fraction (MPU-6000: +-2 %)
    double bias_m_s2 = 0.2;      // m/s^2, +-this per axis (MPU-6000 zero-g +-50 mg X/Y, +-80 mg Z). 0.2 = 20 mg
    double noise_density_m_s2_rthz = 0.0039;  // m/s^2/sqrt(Hz) (MPU-6000: 400 ug/rtHz)
    double bandwidth_hz = 260.0;              // Hz, DLPF setting 0 of the MPU-6000 accelerometer
    double gravity_m_s2 = 9.80665;            // m/s^2, the firmware's g
};

struct MagModelParams {
    double earth_field_gauss = 0.48;  // gauss, 0.25-0.65 on the Earth (paper sec. 6)
    double inclination_deg = 62.0;    // deg, field below the horizon (northern hemisphere)
    // The world frame's -Z is magnetic north (frames.hpp), so a declination only turns the horizontal field away
    // from -Z: leave it 0 to keep the filter's heading and the ground truth in the same frame.
    double declination_deg = 0.0;  // deg, horizontal field east of world -Z
    // Building steel: kept in the vertical plane through north so magnetic north stays world -Z. Gauss.
    Eigen::Vector3d indoor_field_world = Eigen::Vector3d(0.0, -0.03, -0.05);
    Eigen::Vector3d hard_iron_imu = Eigen::Vector3d(0.08, -0.12, 0.05);  // gauss, board field (sensor frame)
    double soft_iron = 0.03;     // fraction, random symmetric soft-iron deviation from identity
    double noise_gauss = 0.002;  // gauss, sd (HMC5983: 2 mG noise floor at +-0.88 Ga)
    double rate_hz = 220.0;      // Hz, the DK1's HMC5983 output rate; readings are held in between
    // A magnet carried past the head: a world-frame field pulse with a Gaussian time envelope.
    bool magnet_enabled = false;
    double magnet_time_s = 10.0;                                          // s, time of the closest pass
    double magnet_duration_s = 1.0;                                       // s, sd of the envelope
    Eigen::Vector3d magnet_field_world = Eigen::Vector3d(0.8, 0.0, 0.0);  // gauss at the closest pass
};

struct ImuModelParams {
    double rate_hz = 1000.0;            // Hz, the DK1's IMU rate
    bool errors_enabled = true;         // false: ideal sensors (no scale, cross-axis, bias, noise); still quantised
    bool quantize = true;               // round to the DK1's 1e-4 units and wrap at the 21-bit range
    double temperature_start_c = 25.0;  // deg C at power-up
    double temperature_rise_c = 10.0;   // deg C, warm-up rise (exponential)
    double temperature_tau_s = 600.0;   // s, warm-up time constant
    GyroModelParams gyro;
    AccelModelParams accel;
    MagModelParams mag;
};

// The DK1's wire format: value rounded to 1e-4 units, then wrapped (not saturated) into the signed 21-bit range
// [-2^20, 2^20 - 1] counts, as the firmware does (dk1-reference sec. 2).
double quantizeDk1(double value);

class SimulatedImu : public SampleGenerator {
public:
    SimulatedImu(HeadMotion motion, const ImuModelParams& params, std::uint64_t seed);

    ImuSample next() override;
    double periodS() const override { return 1.0 / params_.rate_hz; }

    // Ground truth of the last sample returned by next() (world_from_head at its time, etc.).
    const HeadTruth& truth() const { return truth_; }
    // The true rate over the last sample interval (head frame, rad/s): what an ideal gyro integrates exactly.
    const Eigen::Vector3d& trueOmegaHead() const { return omega_true_; }
    const Eigen::Vector3d& trueGyroBias() const { return gyro_bias_now_; }
    const HeadMotion& motion() const { return motion_; }
    const ImuModelParams& params() const { return params_; }

private:
    Eigen::Vector3d magWorld(double t_s) const;

    HeadMotion motion_;
    ImuModelParams params_;
    Rng rng_;
    std::int64_t index_ = 0;
    // Drawn once from the seed.
    Eigen::Matrix3d gyro_k_ = Eigen::Matrix3d::Identity(), accel_k_ = Eigen::Matrix3d::Identity();
    Eigen::Matrix3d soft_iron_ = Eigen::Matrix3d::Identity();
    Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), gyro_tempco_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
    // Per sample.
    Eigen::Quaterniond q_prev_ = Eigen::Quaterniond::Identity();
    Eigen::Vector3d omega_true_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyro_bias_now_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d mag_held_ = Eigen::Vector3d::Zero();
    std::int64_t mag_tick_ = -1;
    HeadTruth truth_;
};

}  // namespace riftlab::tracker::sim
