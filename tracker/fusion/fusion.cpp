#include "tracker/fusion/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tracker/frames.hpp"
#include "tracker/math.hpp"

namespace riftlab::tracker {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

double wrapPi(double a) {
    if (a > kPi || a < -kPi) a = std::remainder(a, 2.0 * kPi);
    return a;
}

// 1 - exp(-dt / tau): the step of a first-order low-pass; 1 when tau <= 0.
double lowpassGain(double dt, double tau) { return tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0; }

constexpr double kOnlineFitInterval = 0.2;  // s between readings given to the on-line hard-iron fit (300 per window)

// Rotation of angle `a` about world up (+Y).
Eigen::Quaterniond yawRotation(double a) {
    const double h = 0.5 * a;
    if (std::abs(h) < 1e-3) {  // the usual per-sample correction: Taylor terms to below 1e-16
        const double h2 = h * h;
        return Eigen::Quaterniond(1.0 - h2 * 0.5 + h2 * h2 * (1.0 / 24.0), 0.0,
                                  h * (1.0 - h2 * (1.0 / 6.0) + h2 * h2 * (1.0 / 120.0)), 0.0);
    }
    return Eigen::Quaterniond(std::cos(h), 0.0, std::sin(h), 0.0);
}

// Heading of a world vector in the horizontal plane: angle from north (-Z) towards east (+X), rad.
double headingOf(const Eigen::Vector3d& v_world) { return std::atan2(v_world.x(), -v_world.z()); }

// exp map of one gyro step: Taylor series for the usual small step (|rv| < 0.05 rad), the exact trigonometric form
// otherwise. Saves sin/cos at 1 kHz; the series multiplies by constant coefficients (a division per term cost more
// than the rest of the gyro step). With h^2 = (theta / 2)^2 < 6.25e-4 the first omitted terms, h^8 / 8! in cos h
// and h^8 / 9! in sin(h) / h, are below 4e-18 relative (a 30th of an ulp), so the series stops before them. Each
// series is summed as (a0 + a1 h^2) + h^4 (a2 + a3 h^2) (Estrin's scheme): the step's rotation is on every
// sample's path to the quaternion, and this takes three dependent operations after h^2 where the nested form
// took nine.
Eigen::Quaterniond stepRotation(const Eigen::Vector3d& rv) {
    const double t2 = rv.squaredNorm();
    if (t2 < 0.05 * 0.05) {
        const double h2 = 0.25 * t2;  // (theta / 2)^2
        const double h4 = h2 * h2;
        const double c = (1.0 - h2 * 0.5) + h4 * (1.0 / 24.0 - h2 * (1.0 / 720.0));
        const double k = (0.5 - h2 * (1.0 / 12.0)) + h4 * (1.0 / 240.0 - h2 * (1.0 / 10080.0));
        return Eigen::Quaterniond(c, rv.x() * k, rv.y() * k, rv.z() * k);
    }
    return quatFromRotationVector(rv);
}

// atan2(y, x) for x > 0 and |y| < 0.1 x by its series (error below 1e-10 rad), else std::atan2: the tilt and
// heading errors are small almost always.
double smallAtan2(double y, double x) {
    if (x > 0.0 && std::abs(y) < 0.1 * x) {
        const double r = y / x;
        const double r2 = r * r;
        return r * (1.0 - r2 * (1.0 / 3.0 - r2 * (1.0 / 5.0 - r2 * (1.0 / 7.0 - r2 * (1.0 / 9.0)))));
    }
    return std::atan2(y, x);
}

Eigen::Vector3d clipBias(const Eigen::Vector3d& b, double clip) { return b.cwiseMax(-clip).cwiseMin(clip); }

// The products a * b of the corrections, whose quaternions have exact zeros, without the products with those
// zeros: adding an exact zero changes no sum, so with the remaining terms grouped as in Eigen's SSE2 product
// (Geometry_SIMD.h: x = (aw bx + ay bz) - (az by - ax bw), ...) the result is Eigen's to the bit, in about half
// the instructions.
// a = (w, x, 0, z), a rotation about a horizontal axis (the tilt correction).
Eigen::Quaterniond tiltTimes(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
    return Eigen::Quaterniond(
        a.w() * b.w() - (a.z() * b.z() + a.x() * b.x()), a.w() * b.x() - (a.z() * b.y() - a.x() * b.w()),
        a.w() * b.y() + (a.z() * b.x() - a.x() * b.z()), a.w() * b.z() + (a.z() * b.w() + a.x() * b.y()));
}

// a = (w, 0, y, 0), a rotation about up (the yaw correction).
Eigen::Quaterniond yawTimes(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
    return Eigen::Quaterniond(a.w() * b.w() - a.y() * b.y(), a.w() * b.x() + a.y() * b.z(),
                              a.w() * b.y() + a.y() * b.w(), a.w() * b.z() - a.y() * b.x());
}

// A world vector (or a matrix column) turned about up by the angle whose cos and sin are c and sn.
template <typename V>
void turnAboutUp(V&& v, double c, double sn) {
    const double x = v.x();
    v.x() = c * x + sn * v.z();
    v.z() = c * v.z() - sn * x;
}

template <typename Turn>
void turnAccelStates(FusionState& st, const Turn& turn) {
    // The accel average lives in the world frame and turns with it. Only the states in use: the Butterworth states
    // once the low-pass runs (zero before, and set when it starts), the start-up sum before (never read after).
    turn(st.acc_lp_world);
    if (st.acc_lp_ready) {
        turn(st.acc_lp_s0);
        turn(st.acc_lp_s1);
    } else {
        turn(st.acc_init_sum);
    }
}

// The world frame turns by the tilt correction corr = (w, x, 0, z), whose rotation matrix is `r`: q and the accel
// average.
void applyTilt(FusionState& st, const Eigen::Quaterniond& corr, const HorizontalAxisRotation& r) {
    st.world_from_imu = tiltTimes(corr, st.world_from_imu);  // normalised in the next update()
    turnAccelStates(st, [&r](Eigen::Vector3d& v) { v = r * v; });
}

// A tilt correction turns the field's horizontal direction too (by about the angle times tan(dip) about the horizontal
// axis normal to north): the yaw residual counts that turn with the yaw corrections.
void tiltHeadingShift(FusionState& st, const Eigen::Quaterniond& corr) {
    const Eigen::Vector3d& f = st.yaw_field_world;
    if (f.x() == 0.0 && f.z() == 0.0) return;
    const Eigen::Vector3d g = corr * f;
    // The heading's change to first order (a tilt correction is a small rotation): d atan2(x, -z).
    const double h2 = f.x() * f.x() + f.z() * f.z();
    st.yaw_corr_sum_rad -= ((g.x() - f.x()) * (-f.z()) + (g.z() - f.z()) * f.x()) / h2;
    st.yaw_field_world = g;
}

void rotateWorldTilt(FusionState& st, const Eigen::Quaterniond& corr) {
    applyTilt(st, corr, HorizontalAxisRotation::fromQuaternion(corr.w(), corr.x(), corr.z()));
}

}  // namespace

Fusion::Fusion(const FusionParams& params) {
    setParams(params);
    reset();
}

void Fusion::setParams(const FusionParams& params) {
    params_ = params;
    gyro_cal_.setParams(params_.gyro_calibration);
    four_point_ = calibration::FourPointCollector(params_.mag_four_point);
    mag_soft_identity_ = params_.mag_calibration.soft_iron == Eigen::Matrix3d::Identity();
    coef_ = Coefficients{};  // recomputed on the next sample
}

void Fusion::reset() {
    state_ = FusionState{};
    diag_ = FusionDiagnostics{};
    omega_imu_.setZero();
    four_point_.reset();
}

void Fusion::updateCoefficients(double dt) {
    if (std::abs(dt - coef_.dt) <= 1e-9 * coef_.dt) return;
    Coefficients& c = coef_;
    c.dt = dt;
    const FusionParams& p = params_;
    const double tau = p.accel_lowpass_tau_s;
    if (!(tau > 0.0)) {  // no averaging: the filter passes the input through
        c.b0 = 1.0;
        c.b1 = c.b2 = c.a1 = c.a2 = 0.0;
    } else {
        // 2nd-order Butterworth low-pass by the bilinear transform, cut-off sqrt(2) / (2 pi tau) (VQF's definition).
        const double fc = kSqrt2 / (2.0 * kPi * tau);
        const double w = std::tan(kPi * std::min(fc * dt, 0.49));
        const double d = w * w + kSqrt2 * w + 1.0;
        c.b0 = w * w / d;
        c.b1 = 2.0 * c.b0;
        c.b2 = c.b0;
        c.a1 = 2.0 * (w * w - 1.0) / d;
        c.a2 = (1.0 - kSqrt2 * w + w * w) / d;
    }
    c.k_rest_lp = lowpassGain(dt, p.rest_filter_tau_s);
    c.k_mag_current = lowpassGain(dt, p.mag_current_tau_s);
    c.k_mag_ref = lowpassGain(dt, p.mag_ref_tau_s);
    c.k_mag = p.mag_tau_s > 0.0 ? std::min(1.0, dt / p.mag_tau_s) : 1.0;
    c.alpha_tilt = p.tilt_tau_s > 0.0 ? std::min(1.0, dt / p.tilt_tau_s) : 1.0;
    // Squared rest thresholds (|d| < thr as |d|^2 < thr^2, no square roots; never true for thr <= 0 or NaN).
    c.rest_gyro_threshold_sq =
        p.rest_gyro_threshold_rad_s > 0.0 ? p.rest_gyro_threshold_rad_s * p.rest_gyro_threshold_rad_s : 0.0;
    c.rest_accel_threshold_sq =
        p.rest_accel_threshold_m_s2 > 0.0 ? p.rest_accel_threshold_m_s2 * p.rest_accel_threshold_m_s2 : 0.0;
    c.accel_spike_check = p.accel_reject_spike_m_s2 < std::numeric_limits<double>::infinity();
    const double sm = std::sin(std::clamp(p.rest_mag_threshold_rad, 0.0, 0.5 * kPi));
    c.rest_mag_sin_sq = p.rest_mag_threshold_rad > 0.0 ? sm * sm : 0.0;
    c.rest_bias_change_sq = p.rest_bias_change_rad_s > 0.0 ? p.rest_bias_change_rad_s * p.rest_bias_change_rad_s : 0.0;
}

void Fusion::initialize(const ImuSample& s) {
    state_ = FusionState{};
    const double n = s.accel_imu.norm();
    if (n > 0.0) {
        // Tilt from the first sample (also with tilt correction off, so that the paper's Fig. 7 "no correction"
        // run starts level); the heading is the minimal rotation's (arbitrary until the mag sets it).
        const Eigen::Vector3d a = s.accel_imu / n;
        const Eigen::Vector3d axis = a.cross(kUpWorld);
        const double sn = axis.norm();
        state_.world_from_imu = sn > 1e-12              ? quatFromAxisAngle(axis / sn, std::atan2(sn, a.dot(kUpWorld)))
                                : a.dot(kUpWorld) > 0.0 ? Eigen::Quaterniond::Identity()
                                                        : quatFromAxisAngle(Eigen::Vector3d::UnitX(), kPi);
    }
    state_.t_s = s.t_s;
    state_.initialized = true;
}

const char* describe(SampleStatus s) {
    switch (s) {
        case SampleStatus::kUsed:
            return "used";
        case SampleStatus::kFirst:
            return "first sample";
        case SampleStatus::kGapReset:
            return "used after a gap (orientation taken again)";
        case SampleStatus::kNonFinite:
            return "skipped: not finite";
        case SampleStatus::kTimeBackwards:
            return "skipped: time going back";
        case SampleStatus::kDuplicateTime:
            return "skipped: duplicate time";
        case SampleStatus::kImplausible:
            return "skipped: beyond the physical limits";
    }
    return "unknown";
}

SampleStatus Fusion::update(const ImuSample& s) {
    // Every axis within the physical limits (false for NaN too) and time moving on: the usual sample. Anything
    // else takes the exact tests below (non-finite or out of order first, then implausible).
    const Eigen::Vector3d& g = s.gyro_imu;
    const Eigen::Vector3d& a = s.accel_imu;
    const bool usual = std::abs(g.x()) <= kMaxGyroRadS && std::abs(g.y()) <= kMaxGyroRadS &&
                       std::abs(g.z()) <= kMaxGyroRadS && std::abs(a.x()) <= kMaxAccelM_S2 &&
                       std::abs(a.y()) <= kMaxAccelM_S2 && std::abs(a.z()) <= kMaxAccelM_S2 && std::isfinite(s.t_s) &&
                       (!state_.initialized || s.t_s > state_.t_s);
    if (!usual) {
        ++diag_.rejected_samples;
        if (!(std::isfinite(s.t_s) && g.allFinite() && a.allFinite())) return SampleStatus::kNonFinite;
        if (state_.initialized && s.t_s < state_.t_s) return SampleStatus::kTimeBackwards;
        if (state_.initialized && s.t_s == state_.t_s) return SampleStatus::kDuplicateTime;
        ++diag_.implausible_samples;  // finite and in order, so beyond a limit
        return SampleStatus::kImplausible;
    }
    ++diag_.samples;
    if (!state_.initialized) {
        initialize(s);
        omega_imu_ = gyro_cal_.apply(s.gyro_imu, s.temperature_c);
        return SampleStatus::kFirst;
    }
    double dt = s.t_s - state_.t_s;
    diag_.tilt_correction_rad = 0.0;
    diag_.yaw_correction_rad = 0.0;
    diag_.yaw_north_rad = 0.0;
    if (dt > params_.max_dt_s) {
        ++diag_.time_gaps;
        reconnect(s);
        // The heading from this sample's reading at once (its first 1/n step takes it whole), so that the
        // re-acquisition starts from the full orientation.
        if (params_.mag_enabled && s.mag_valid && s.mag_imu.allFinite() && state_.mag_norm_lp > 0.0) {
            magStep(s, std::max(params_.correction_interval_s, 1e-3));
        }
        diag_.reference_count = static_cast<int>(state_.mag_references.size());
        return SampleStatus::kGapReset;
    }
    diag_.reacquiring = state_.reacquire_left_s > 0.0;
    if (diag_.reacquiring) state_.reacquire_left_s -= dt;
    state_.t_s = s.t_s;
    state_.run_time_s += dt;
    diag_.dt_s = dt;
    updateCoefficients(dt);

    const Eigen::Vector3d gyro_cal = gyro_cal_.apply(s.gyro_imu, s.temperature_c);
    omega_imu_ = gyro_cal - state_.gyro_bias_imu;
    // Eqs. (1)-(2): body-frame rate, right multiplication; exact for a constant rate over the interval.
    // Normalised once per sample, with the factor of the quaternion as it enters the step (the previous sample's
    // products and corrections leave |q|^2 = 1 + e, e ~ 1e-16, where (3 - |q|^2) / 2 equals 1 / |q| to 3 e^2 / 8:
    // no square root or division). The factor is computed beside the product, not after it, so the quaternion's
    // chain from one sample to the next is one product and one scaling. A state far from unit (setState) gets the
    // exact normalisation first.
    Eigen::Quaterniond& q = state_.world_from_imu;
    const double n2 = q.squaredNorm();
    double unit = 1.5 - 0.5 * n2;
    if (!(std::abs(n2 - 1.0) < 1e-8)) {
        q.normalize();
        unit = 1.0;
    }
    q = q * stepRotation(omega_imu_ * dt);
    q.coeffs() *= unit;

    restStep(gyro_cal, s, dt);
    if (params_.tilt_enabled) tiltStep(s.accel_imu, dt);
    if (params_.mag_enabled) {
        // Valid and every axis within the limit (false for NaN too): finite and plausible in one range test per
        // axis; the exact finite test only for a reading that fails it.
        const Eigen::Vector3d& m = s.mag_imu;
        const bool mag_usable = s.mag_valid && std::abs(m.x()) <= kMaxMagNorm && std::abs(m.y()) <= kMaxMagNorm &&
                                std::abs(m.z()) <= kMaxMagNorm;
        if (!mag_usable && s.mag_valid && m.allFinite()) ++diag_.mag_implausible;
        if (mag_usable) {
            const double mag_dt = dt + state_.mag_skipped_dt_s;  // the time since the last reading, not just this dt
            state_.mag_skipped_dt_s = 0.0;
            // The yaw step runs at most every correction_interval_s, on the accumulated interval (once a field norm
            // exists); in between the reading only adds its interval.
            if (params_.correction_interval_s > 0.0 && state_.mag_norm_lp > 0.0) {
                state_.mag_pending_dt_s += mag_dt;
                if (state_.mag_pending_dt_s >= params_.correction_interval_s) {
                    const double step_dt = state_.mag_pending_dt_s;
                    state_.mag_pending_dt_s = 0.0;
                    magStep(s, step_dt);
                }
            } else {
                magStep(s, mag_dt);
            }
        } else {
            state_.mag_skipped_dt_s += dt;
            ++diag_.mag_absent;
        }
    }
    diag_.reference_count = static_cast<int>(state_.mag_references.size());
    if (params_.rest_bias_enabled || params_.motion_bias_enabled) {
        state_.bias_corr_dt_s += dt;
        if (state_.bias_corr_dt_s >= params_.bias_update_interval_s) biasStep(state_.bias_corr_dt_s);
    }
    return SampleStatus::kUsed;
}

void Fusion::reconnect(const ImuSample& s) {
    // The head may have turned any amount while no samples came: the tilt is taken again from this accelerometer
    // reading (the nearest rotation of the estimate that levels it, so the heading stays where it was) and averaged
    // afresh; the heading is re-found from the magnetometer from its first reading once north is known.
    FusionState& st = state_;
    st.t_s = s.t_s;
    diag_.dt_s = 0.0;
    ++diag_.reconnects;
    const double n = s.accel_imu.norm();
    if (n > 0.0 && params_.tilt_enabled) {
        const Eigen::Vector3d a_world = st.world_from_imu * (s.accel_imu / n);
        const Eigen::Vector3d axis = a_world.cross(kUpWorld);
        const double sn = axis.norm();
        if (sn > 1e-12) {
            rotateWorld(quatFromAxisAngle(axis / sn, std::atan2(sn, a_world.dot(kUpWorld))));
        }
    }
    st.acc_lp_ready = false;
    st.acc_init_sum.setZero();
    st.acc_init_time_s = 0.0;
    st.acc_lp_s0.setZero();
    st.acc_lp_s1.setZero();
    st.acc_lp_world = st.world_from_imu * s.accel_imu;
    st.tilt_pending_dt_s = 0.0;
    st.rest_lp_ready = false;
    st.rest_mag_ready = false;
    st.rest_time_s = 0.0;
    st.bias_lp_ready = false;
    st.bias_lp_turn_c = 1.0;
    st.bias_lp_turn_s = 0.0;
    st.bias_corr_dt_s = 0.0;
    st.tilt_corr_world.setZero();
    resetYawResidual();
    st.mag_pending_dt_s = 0.0;
    st.mag_skipped_dt_s = 0.0;
    if (st.mag_north_defined) st.mag_init_k = 1.0;  // the first reading sets the heading, then the 1/n mean
    st.mag_online_gap_watch_s = st.mag_model_fits ? params_.mag_online.min_time_s : 0.0;
    st.reacquire_left_s = params_.gap_reacquire_s;
    diag_.reacquiring = true;
    omega_imu_ = gyro_cal_.apply(s.gyro_imu, s.temperature_c) - st.gyro_bias_imu;
}

void Fusion::biasStep(double dt) {
    FusionState& st = state_;
    const FusionParams& p = params_;
    st.bias_corr_dt_s = 0.0;
    const Eigen::Vector3d tilt_rate = st.tilt_corr_world / dt;  // rad/s, world frame
    st.tilt_corr_world.setZero();
    const bool yaw_valid = st.yaw_slope_ready;
    st.yaw_slope_ready = false;

    // Variances in (rad/s)^2. The covariance grows by (0.1 deg/s)^2 per forgetting time (VQF's biasV), and each
    // kind of measurement has the noise W = p^2 / V + p that makes its steady covariance p = sigma^2.
    const double ref_sd = 0.1 * kDegToRad;
    const double v = p.bias_forgetting_time_s > 0.0 ? ref_sd * ref_sd * dt / p.bias_forgetting_time_s : 0.0;
    const double p0 = p.bias_sigma_init_rad_s * p.bias_sigma_init_rad_s;
    const auto noise = [v](double sigma) {
        const double pp = sigma * sigma;
        return v > 0.0 ? pp * pp / v + pp : pp;
    };
    if (!st.bias_ready) {
        st.bias_p = p0 * Eigen::Matrix3d::Identity();
        st.bias_ready = true;
    }
    for (int i = 0; i < 3; ++i) {
        if (st.bias_p(i, i) < p0) st.bias_p(i, i) += v;
    }
    st.bias_p_max3_sq = 9.0 * st.bias_p.diagonal().maxCoeff();

    // Low-passes of R and R b: the tilt loop's (the accel average's Butterworth) and the yaw loop's (1st order).
    const Eigen::Matrix3d r = st.world_from_imu.toRotationMatrix();
    const Eigen::Vector3d rb = r * st.gyro_bias_imu;
    // The accel average's Butterworth (updateCoefficients) for this interval, cached for the usual one.
    if (!(std::abs(dt - coef_.bias_dt) <= 1e-9 * coef_.bias_dt)) {
        coef_.bias_dt = dt;
        coef_.bias_b0 = 1.0;
        coef_.bias_a1 = coef_.bias_a2 = 0.0;
        if (p.accel_lowpass_tau_s > 0.0) {
            const double fc = kSqrt2 / (2.0 * kPi * p.accel_lowpass_tau_s);
            const double wc = std::tan(kPi * std::min(fc * dt, 0.49));
            const double d = wc * wc + kSqrt2 * wc + 1.0;
            coef_.bias_b0 = wc * wc / d;
            coef_.bias_a1 = 2.0 * (wc * wc - 1.0) / d;
            coef_.bias_a2 = (1.0 - kSqrt2 * wc + wc * wc) / d;
        }
    }
    const double b0 = coef_.bias_b0, a1 = coef_.bias_a1, a2 = coef_.bias_a2;
    flushBiasLpTurn();
    if (!st.bias_lp_ready) {  // started in the steady state at the current value
        st.bias_r_lp[0] = r;
        st.bias_r_lp[1] = (1.0 - b0) * r;
        st.bias_r_lp[2] = (b0 - a2) * r;
        st.bias_rb_lp[0] = rb;
        st.bias_rb_lp[1] = (1.0 - b0) * rb;
        st.bias_rb_lp[2] = (b0 - a2) * rb;
        st.bias_lp_ready = true;
        return;  // the residuals of this interval belong to the low-passes' start
    }
    // Direct form II transposed ([0] output, [1] and [2] states), b1 = 2 b0, b2 = b0.
    {
        const Eigen::Matrix3d y = b0 * r + st.bias_r_lp[1];
        st.bias_r_lp[1] = 2.0 * b0 * r - a1 * y + st.bias_r_lp[2];
        st.bias_r_lp[2] = b0 * r - a2 * y;
        st.bias_r_lp[0] = y;
        const Eigen::Vector3d yb = b0 * rb + st.bias_rb_lp[1];
        st.bias_rb_lp[1] = 2.0 * b0 * rb - a1 * yb + st.bias_rb_lp[2];
        st.bias_rb_lp[2] = b0 * rb - a2 * yb;
        st.bias_rb_lp[0] = yb;
    }

    Eigen::Matrix3d h;
    Eigen::Vector3d e;
    Eigen::Vector3d w;
    const Eigen::Vector3d& b = st.gyro_bias_imu;
    // The rest's low-passed gyro, one entry per update while the rest lasts; the bias at rest reads the entry of
    // rest_delay_s ago once the rest has lasted rest_min_time_s more.
    const int hist_n = static_cast<int>(st.rest_gyro_hist.size());
    const int delay = std::clamp(static_cast<int>(std::lround(p.rest_delay_s / dt)), 0, hist_n - 1);
    if (st.rest_time_s > 0.0) {
        st.rest_gyro_hist[static_cast<std::size_t>(st.rest_gyro_hist_next)] = st.rest_gyro_lp;
        st.rest_gyro_hist_next = (st.rest_gyro_hist_next + 1) % hist_n;
        st.rest_gyro_hist_count = std::min(st.rest_gyro_hist_count + 1, hist_n);
    } else {
        st.rest_gyro_hist_count = 0;
    }
    const bool rest_known =
        diag_.at_rest && st.rest_gyro_hist_count > delay && st.rest_time_s >= p.rest_min_time_s + delay * dt;
    if (rest_known && p.rest_bias_enabled) {
        // At rest the true rate is zero: the low-passed calibrated gyro (of a moment known to be still) is the bias.
        h.setIdentity();
        const int at = ((st.rest_gyro_hist_next - 1 - delay) % hist_n + hist_n) % hist_n;
        e = st.rest_gyro_hist[static_cast<std::size_t>(at)] - b;
        w.setConstant(noise(p.bias_sigma_rest_rad_s));
    } else if (diag_.at_rest && p.rest_bias_enabled) {
        return;  // still, but not long enough to know: no measurement (a motion bias update would read it as motion)
    } else if (p.motion_bias_enabled) {
        // The correction rate c of a loop that follows the drift: R b = LP(R b_hat) - c, so the measurement of the
        // world-frame bias is LP(R b_hat) - c against the model LP(R) b.
        const Eigen::Matrix3d& rl = st.bias_r_lp[0];
        h = rl;
        e.x() = -tilt_rate.x() + st.bias_rb_lp[0].x() - rl.row(0).dot(b);
        e.z() = -tilt_rate.z() + st.bias_rb_lp[0].z() - rl.row(2).dot(b);
        const double wm = noise(p.bias_sigma_motion_rad_s);
        w.x() = w.z() = p.tilt_enabled ? wm : 1e12 * wm;
        if (yaw_valid) {
            // The residual's slope is minus the remaining bias about up (the heading error falls as the estimate turns
            // too far): its measurement of R b is R b_hat - slope.
            h.row(1) = st.yaw_slope_r.transpose();
            e.y() = -st.yaw_slope_rad_s;
            w.y() = p.bias_sigma_mag_rad_s * p.bias_sigma_mag_rad_s;
        }
        // A slope far outside what the bias and its covariance allow (3 sd) is a change of the field or model.
        const bool yaw_gated =
            yaw_valid && e.y() * e.y() > 9.0 * ((h.row(1) * st.bias_p * h.row(1).transpose()).value() + w.y());
        if (!yaw_valid || yaw_gated) {
            // Unobserved about up: pulled very weakly towards zero (VQF's vertical forgetting), so it cannot wander.
            h.row(1) = rl.row(1);
            e.y() = -rl.row(1).dot(b);
            w.y() = 1e4 * wm;
        }
    } else {
        return;
    }
    const double clip = p.bias_clip_rad_s;
    e = e.cwiseMax(-clip).cwiseMin(clip);
    const Eigen::Matrix3d pht = st.bias_p * h.transpose();
    Eigen::Matrix3d s_mat = h * pht;
    s_mat.diagonal() += w;
    const Eigen::Matrix3d k = pht * s_mat.inverse();
    st.gyro_bias_imu = clipBias(b + k * e, clip);
    st.bias_p -= k * h * st.bias_p;
    st.bias_p = 0.5 * (st.bias_p + st.bias_p.transpose()).eval();
    st.bias_p_max3_sq = 9.0 * st.bias_p.diagonal().maxCoeff();
    diag_.bias_sd_rad_s = st.bias_p.diagonal().cwiseMax(0.0).cwiseSqrt();
}

void Fusion::rotateWorld(const Eigen::Quaterniond& corr) {
    state_.world_from_imu = corr * state_.world_from_imu;  // normalised in the next update()
    // The accel average lives in the world frame: it turns with the world.
    const Eigen::Matrix3d r = corr.toRotationMatrix();
    state_.acc_lp_s0 = r * state_.acc_lp_s0;
    state_.acc_lp_s1 = r * state_.acc_lp_s1;
    state_.acc_lp_world = r * state_.acc_lp_world;
    state_.acc_init_sum = r * state_.acc_init_sum;
    flushBiasLpTurn();  // the turns about up before this one
    for (int i = 0; i < 3; ++i) {
        state_.bias_r_lp[i] = r * state_.bias_r_lp[i];
        state_.bias_rb_lp[i] = r * state_.bias_rb_lp[i];
    }
}

void Fusion::resetYawResidual() {
    FusionState& st = state_;
    st.yaw_corr_sum_rad = 0.0;
    st.yaw_field_world.setZero();
    st.yaw_eu_sum = st.yaw_eu_t_sum = 0.0;
    st.yaw_eu_r_sum.setZero();
    st.yaw_eu_n = 0;
    st.yaw_eu_interval_s = 0.0;
    st.yaw_eu_prev_valid = false;
    st.yaw_eu_intervals = 0;
    st.yaw_slope_ready = false;
}

void Fusion::yawResidualStep(double err, const Eigen::Vector3d& up_row, double dt) {
    FusionState& st = state_;
    const FusionParams& p = params_;
    // The heading error with every correction since the anchor added back: it moves only by the remaining drift
    // (and the readings' own error), whatever the gains. Its mean over each interval, and the slope between two.
    st.yaw_eu_sum += err + st.yaw_corr_sum_rad;
    st.yaw_eu_t_sum += st.run_time_s;
    st.yaw_eu_r_sum += up_row;
    ++st.yaw_eu_n;
    st.yaw_eu_interval_s += dt;
    if (st.yaw_eu_interval_s < p.bias_mag_interval_s) return;
    const double n = static_cast<double>(st.yaw_eu_n);
    const double mean = st.yaw_eu_sum / n;
    const double t = st.yaw_eu_t_sum / n;
    const Eigen::Vector3d r = st.yaw_eu_r_sum / n;
    // The first interval after an anchor only starts the series (its readings straddle the change that reset it).
    if (st.yaw_eu_prev_valid && st.yaw_eu_intervals >= 2 && t - st.yaw_eu_prev_t > 0.25 * p.bias_mag_interval_s) {
        const double slope = (mean - st.yaw_eu_prev) / (t - st.yaw_eu_prev_t);
        if (std::abs(slope) < p.bias_clip_rad_s) {  // a larger one is a jump of the field or model, not a bias
            st.yaw_slope_rad_s = slope;
            st.yaw_slope_r = 0.5 * (r + st.yaw_eu_prev_r);
            st.yaw_slope_ready = true;
        }
    }
    st.yaw_eu_prev = mean;
    st.yaw_eu_prev_t = t;
    st.yaw_eu_prev_r = r;
    st.yaw_eu_prev_valid = true;
    ++st.yaw_eu_intervals;
    st.yaw_eu_sum = st.yaw_eu_t_sum = 0.0;
    st.yaw_eu_r_sum.setZero();
    st.yaw_eu_n = 0;
    st.yaw_eu_interval_s = 0.0;
}

void Fusion::rotateWorldYaw(const Eigen::Quaterniond& corr) {
    state_.world_from_imu = yawTimes(corr, state_.world_from_imu);  // normalised in the next update()
    // corr = (w, 0, y, 0): the rotation matrix of rotateWorld() reduced to its non-zero terms (c = 1 - 2 y^2,
    // s = 2 w y); the dropped terms are exact zeros, so the result is the same.
    const double c = 1.0 - 2.0 * corr.y() * corr.y();
    const double sn = 2.0 * corr.y() * corr.w();
    turnAccelStates(state_, [c, sn](Eigen::Vector3d& v) { turnAboutUp(v, c, sn); });
    if (state_.bias_lp_ready) {
        // The tilt loop's low-passes of R and R b are world vectors too; they are read only at the next bias
        // update, so the turns about up are composed (their angles add) and applied to them once, there.
        FusionState& st = state_;
        const double pc = st.bias_lp_turn_c, ps = st.bias_lp_turn_s;
        st.bias_lp_turn_c = c * pc - sn * ps;
        st.bias_lp_turn_s = sn * pc + c * ps;
    }
}

void Fusion::flushBiasLpTurn() {
    FusionState& st = state_;
    const double c = st.bias_lp_turn_c, sn = st.bias_lp_turn_s;
    st.bias_lp_turn_c = 1.0;
    st.bias_lp_turn_s = 0.0;
    if (sn == 0.0 && c == 1.0) return;
    for (int i = 0; i < 3; ++i) {
        for (int col = 0; col < 3; ++col) turnAboutUp(st.bias_r_lp[i].col(col), c, sn);
        turnAboutUp(st.bias_rb_lp[i], c, sn);
    }
}

// restStep and tiltStep are inlined into update(), their only caller (every sample): the calls and the registers
// they save cost about as much as restStep's own work.
[[gnu::always_inline]] inline void Fusion::restStep(const Eigen::Vector3d& gyro_cal, const ImuSample& s, double dt) {
    FusionState& st = state_;
    const Eigen::Vector3d& accel = s.accel_imu;
    // The raw reading: its offsets are constant in the imu frame, so only a turn of the head moves it.
    const bool mag_in = s.mag_valid && s.mag_imu.allFinite() && s.mag_imu.squaredNorm() > 0.0;
    if (!st.rest_lp_ready) {
        st.rest_gyro_lp = gyro_cal;
        st.rest_acc_lp = accel;
        st.rest_lp_ready = true;
        st.rest_mag_ready = false;
        return;
    }
    const double k = coef_.k_rest_lp;
    st.rest_gyro_lp += k * (gyro_cal - st.rest_gyro_lp);
    st.rest_acc_lp += k * (accel - st.rest_acc_lp);
    if (mag_in) {
        if (!st.rest_mag_ready) {
            st.rest_mag_lp = s.mag_imu;
            st.rest_mag_ready = true;
        } else {
            st.rest_mag_lp += k * (s.mag_imu - st.rest_mag_lp);
        }
    }
    bool still =
        (gyro_cal - st.rest_gyro_lp).squaredNorm() < coef_.rest_gyro_threshold_sq &&
        (accel - st.rest_acc_lp).squaredNorm() < coef_.rest_accel_threshold_sq &&
        st.rest_gyro_lp.cwiseAbs().maxCoeff() < params_.bias_clip_rad_s &&
        (st.rest_gyro_lp - st.gyro_bias_imu).squaredNorm() < std::max(coef_.rest_bias_change_sq, st.bias_p_max3_sq);
    if (still && st.rest_mag_ready && coef_.rest_mag_sin_sq > 0.0) {
        if (st.rest_time_s == 0.0) st.rest_mag_start = st.rest_mag_lp;
        // sin^2 of the angle between the low-passed field now and at the rest's start, without a square root.
        const double c2 = st.rest_mag_lp.cross(st.rest_mag_start).squaredNorm();
        still = c2 < coef_.rest_mag_sin_sq * st.rest_mag_lp.squaredNorm() * st.rest_mag_start.squaredNorm();
    }
    st.rest_time_s = still ? st.rest_time_s + dt : 0.0;
    diag_.at_rest = st.rest_time_s >= params_.rest_min_time_s;
}

[[gnu::always_inline]] inline void Fusion::tiltStep(const Eigen::Vector3d& accel, double dt) {
    FusionState& st = state_;
    if (params_.accel_reject_norm_rel < std::numeric_limits<double>::infinity() &&
        !(std::abs(accel.norm() / kStandardGravity - 1.0) <= params_.accel_reject_norm_rel)) {
        ++diag_.accel_rejected;  // far from g: mostly linear acceleration (eq. 9 preprocessing)
        return;
    }
    const Eigen::Vector3d a_world = st.world_from_imu * accel;  // eq. (8)
    if (!st.acc_lp_ready) {
        // Start-up: the plain mean (eq. 9 literally) until one time constant has been averaged, then the
        // low-pass starts in its steady state at that mean.
        st.acc_init_sum += a_world * dt;
        st.acc_init_time_s += dt;
        st.acc_lp_world = st.acc_init_time_s > 0.0 ? Eigen::Vector3d(st.acc_init_sum / st.acc_init_time_s) : a_world;
        if (st.acc_init_time_s >= params_.accel_lowpass_tau_s) {
            st.acc_lp_ready = true;
            st.acc_lp_s0 = (1.0 - coef_.b0) * st.acc_lp_world;
            st.acc_lp_s1 = (coef_.b2 - coef_.a2) * st.acc_lp_world;
        }
    } else {
        if (coef_.accel_spike_check && (a_world - st.acc_lp_world).norm() > params_.accel_reject_spike_m_s2) {
            ++diag_.accel_rejected;  // differs strongly from the recent average
            return;
        }
        // Direct form II transposed. b1 = 2 b0 and b2 = b0 exactly (updateCoefficients), so b1 a = 2 (b0 a) and
        // b2 a = b0 a to the last bit: one product per axis instead of three.
        const Coefficients& c = coef_;
        if (params_.accel_lowpass_tau_s > 0.0) {
            const Eigen::Vector3d b0a = c.b0 * a_world;
            const Eigen::Vector3d y = b0a + st.acc_lp_s0;
            st.acc_lp_s0 = 2.0 * b0a - c.a1 * y + st.acc_lp_s1;
            st.acc_lp_s1 = b0a - c.a2 * y;
            st.acc_lp_world = y;
        } else {  // no averaging (b0 = 1, the rest 0)
            const Eigen::Vector3d y = c.b0 * a_world + st.acc_lp_s0;
            st.acc_lp_s0 = c.b1 * a_world - c.a1 * y + st.acc_lp_s1;
            st.acc_lp_s1 = c.b2 * a_world - c.a2 * y;
            st.acc_lp_world = y;
        }
    }
    double corr_dt = dt;
    if (st.acc_lp_ready && params_.correction_interval_s > 0.0) {
        st.tilt_pending_dt_s += dt;
        if (st.tilt_pending_dt_s < params_.correction_interval_s) return;
        corr_dt = st.tilt_pending_dt_s;
        st.tilt_pending_dt_s = 0.0;
    }
    const double alpha = params_.tilt_tau_s > 0.0 ? std::min(1.0, corr_dt / params_.tilt_tau_s) : 1.0;
    if (alpha < 1.0) {
        const double ln = st.acc_lp_world.norm();
        if (!(ln > 0.0)) return;
        const Eigen::Vector3d v = st.acc_lp_world / ln;
        // Eq. (10): tilt axis in the horizontal plane, v x up = (-v.z, 0, v.x), angle phi between v and up
        // (v . up = v.y), up being +Y.
        const double s = std::sqrt(v.z() * v.z() + v.x() * v.x());
        const double phi = smallAtan2(s, v.y());
        diag_.tilt_error_rad = phi;
        if (s < 1e-12) return;
        const double angle = alpha * phi;
        diag_.tilt_correction_rad = angle;
        const Eigen::Vector3d axis = Eigen::Vector3d(-v.z(), 0.0, v.x()) / s;
        st.tilt_corr_world += angle * axis;
        const Eigen::Quaterniond corr = quatFromAxisAngle(axis, angle);
        tiltHeadingShift(st, corr);
        rotateWorldTilt(st, corr);
        return;
    }
    // alpha = 1 (the default), the same for the average l: with v = l / |l|, phi = atan2(|l| sin phi, |l| cos phi =
    // l.y), and the rotation taking v onto up is c = |l| (1 + v.up, v x up) = (|l| + l.y, -l.z, 0, l.x)
    // normalised, no trigonometry. Its rotation matrix takes 2 / |c|^2, not |c|: the accel states wait for one
    // square root (|l|) and one division instead of two of each (the same to rounding).
    const Eigen::Vector3d& l = st.acc_lp_world;
    const double h2 = l.x() * l.x() + l.z() * l.z();  // (|l| sin phi)^2
    const double ln = std::sqrt(h2 + l.y() * l.y());
    if (!(ln > 0.0)) return;
    const double h = std::sqrt(h2);
    const double phi = smallAtan2(h, l.y());
    diag_.tilt_error_rad = phi;
    if (h < 1e-12 * ln) return;  // |v x up| < 1e-12
    diag_.tilt_correction_rad = phi;
    st.tilt_corr_world += (phi / h) * Eigen::Vector3d(-l.z(), 0.0, l.x());
    const double cw = ln + l.y();
    const double cx = -l.z();
    const double cz = l.x();
    const double n2 = cw * cw + h2;
    const double inv_n = 1.0 / std::sqrt(n2);
    const Eigen::Quaterniond corr(cw * inv_n, cx * inv_n, 0.0, cz * inv_n);
    tiltHeadingShift(st, corr);
    applyTilt(st, corr, HorizontalAxisRotation::fromQuaternion(cw, cx, cz, 2.0 / n2));
}

void Fusion::restartMagField() {
    // Learn the field's norm and dip again and store fresh references (the current heading is kept unless north is
    // also taken again).
    state_.mag_ref_norm = 0.0;
    state_.mag_norm_lp = 0.0;
    state_.mag_candidate_time_s = 0.0;
    state_.mag_references.clear();
    resetYawResidual();
}

void Fusion::refindHeading() {
    if (params_.mag_reconverge_samples > 0.0) {
        state_.mag_init_k = std::max(state_.mag_init_k, 1.0 / params_.mag_reconverge_samples);
    }
}

Eigen::Vector3d Fusion::onlineHardIronStep(const Eigen::Vector3d& m, double dt) {
    FusionState& st = state_;
    const FusionParams& p = params_;
    // The fit's orientation leaves out the yaw corrections (the gyro's heading): corrections made with a badly
    // calibrated field must not make the earth field look orientation-dependent. One reading per kOnlineFitInterval
    // is plenty for a 60 s window and keeps the cost per sample down.
    st.mag_online_pending_dt_s += dt;
    // A field judged disturbed (a magnet in the room) is kept out of the window: it does not fit one earth field,
    // and in the window it would keep every later solve from passing the residual test.
    if (st.mag_disturbed && st.mag_ref_norm > 0.0 && (st.mag_online_applied || st.mag_model_fits)) {
        st.mag_online_pending_dt_s = 0.0;
    }
    if (st.mag_online_pending_dt_s >= kOnlineFitInterval) {
        calibration::addOnlineHardIron(st.mag_online, p.mag_online, st.mag_fit_from_world * st.world_from_imu, m,
                                       st.mag_online_pending_dt_s);
        st.mag_online_pending_dt_s = 0.0;
    }
    st.mag_online_solve_dt_s += dt;
    if (st.mag_online_solve_dt_s >= p.mag_online_solve_interval_s) {
        st.mag_online_solve_dt_s = 0.0;
        const calibration::OnlineHardIronEstimate e =
            calibration::solveOnlineHardIron(st.mag_online, p.mag_online, st.mag_online_hard_iron);
        diag_.mag_online_spread = e.spread;
        diag_.mag_online_residual_rel = e.residual_rel;
        diag_.mag_online_usable = e.usable;
        // The applied model explains the window's readings (whether or not the head turned enough to fit a new one).
        st.mag_model_fits =
            st.mag_online.time_s >= p.mag_online.min_time_s && e.prior_residual_rel <= p.mag_online.max_residual_rel;
        // A window the readings no longer fit for half its length while the field is undisturbed now (a magnet
        // passed before the first fit) is started afresh rather than waited out: the fit cannot stay stuck. (While
        // the field is disturbed, e.g. a magnet fixed to the head, the window is kept.)
        const bool misfit = st.mag_online.time_s >= p.mag_online.min_time_s &&
                            e.residual_rel > p.mag_online.max_residual_rel && !st.mag_disturbed;
        st.mag_online_misfit_s = misfit ? st.mag_online_misfit_s + p.mag_online_solve_interval_s : 0.0;
        // After a reconnect the head's unseen turn is known only as well as the model gives the heading at the new
        // orientation, so the readings after the gap may sit a few degrees about up off those before: if the
        // model that fitted the window before the gap stops fitting it, the window starts afresh (the offset kept).
        const bool gap_misfit = st.mag_online_gap_watch_s > 0.0 && !st.mag_model_fits;
        st.mag_online_gap_watch_s = std::max(0.0, st.mag_online_gap_watch_s - p.mag_online_solve_interval_s);
        if (gap_misfit) st.mag_online_gap_watch_s = 0.0;
        if (gap_misfit || st.mag_online_misfit_s > 0.5 * p.mag_online.tau_s) {
            st.mag_online = calibration::OnlineHardIronState{};
            st.mag_online_misfit_s = 0.0;
            ++diag_.mag_online_restarts;
        }
        const bool significant =
            st.mag_online_applied || e.hard_iron_imu.norm() > p.mag_online_min_offset_rel * e.field_world.norm();
        if (e.usable && significant) {
            const double change = (e.hard_iron_imu - st.mag_online_hard_iron).norm();
            if (st.north_sums_ready) {
                // The magnetometer's model changes where north appears, not the head: the frame takes the heading
                // of the first north readings' mean field under the new offset. (Not the change of that heading
                // from the old offset: under a wrong offset the booked 1/n mean of the readings' headings differs
                // from their mean field's heading by degrees, and that difference would stay in the view.)
                const Eigen::Vector3d v_new = st.north_sum_rm - st.north_sum_r * e.hard_iron_imu;
                const double north_rad = wrapPi(headingOf(v_new) - st.north_ref_heading_rad);
                diag_.yaw_north_rad += wrapPi(north_rad - st.north_booked_rad);
                st.north_booked_rad = north_rad;
            }
            // The headings the readings give change: beyond a fifth of the restart's threshold the yaw residual
            // takes a new anchor (smaller steps move it far less than a reading's noise).
            if (change > 0.2 * p.mag_online_reset_rel * e.field_world.norm()) resetYawResidual();
            st.mag_online_hard_iron = e.hard_iron_imu;
            st.mag_online_applied = true;
            if (change > p.mag_online_reset_rel * e.field_world.norm()) {
                // The calibrated field changes, and the headings measured with the old offset were wrong: take north
                // from the new field and find the heading with the 1/n gains.
                restartMagField();
                st.mag_north_defined = false;
                refindHeading();
                ++diag_.mag_online_resets;
            }
        }
    }
    return st.mag_online_applied ? Eigen::Vector3d(m - st.mag_online_hard_iron) : m;
}

void Fusion::magStep(const ImuSample& s, double dt) {
    FusionState& st = state_;
    const FusionParams& p = params_;
    const bool per_sample = dt == coef_.dt;
    // The accumulated interval is nearly always the same (to rounding): its gains are cached, as updateCoefficients
    // does.
    if (!per_sample && !(std::abs(dt - coef_.corr_dt) <= 1e-9 * coef_.corr_dt)) {
        coef_.corr_dt = dt;
        coef_.corr_k_mag_current = lowpassGain(dt, p.mag_current_tau_s);
        coef_.corr_k_mag_ref = lowpassGain(dt, p.mag_ref_tau_s);
    }
    if (p.mag_auto_calibration && four_point_.add(st.world_from_imu, s.mag_imu)) {
        st.mag_auto_calibration = calibration::MagCalibration{*four_point_.result(), Eigen::Matrix3d::Identity()};
        st.mag_auto_calibrated = true;
        ++diag_.mag_auto_fits;
        restartMagField();  // the calibrated field changes
    }
    // Identity soft iron (the default): m - hard_iron, which is what the matrix product gives exactly.
    Eigen::Vector3d m = st.mag_auto_calibrated ? st.mag_auto_calibration.apply(s.mag_imu)
                        : mag_soft_identity_   ? Eigen::Vector3d(s.mag_imu - p.mag_calibration.hard_iron)
                                               : p.mag_calibration.apply(s.mag_imu);
    const Eigen::Vector3d m_static = m;
    if (p.mag_online_hard_iron && m.allFinite()) m = onlineHardIronStep(m, dt);
    const double norm = m.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) {
        ++diag_.mag_rejected;
        return;
    }
    const Eigen::Vector3d m_world = st.world_from_imu * m;
    const double dip = std::asin(std::clamp(-m_world.y() / norm, -1.0, 1.0));  // below horizontal (up = +Y)
    if (!magFieldUsable(norm, dip, dt, per_sample)) {
        ++diag_.mag_rejected;
        return;
    }
    const double horizontal = std::sqrt(m_world.x() * m_world.x() + m_world.z() * m_world.z());
    if (horizontal < p.mag_min_horizontal_rel * norm) {
        ++diag_.mag_rejected;  // field nearly vertical: no heading information
        return;
    }
    MagReference* ref = magReferenceFor(m_world);
    if (!ref) {
        ++diag_.mag_rejected;  // none near and no room for another
        return;
    }
    headingCorrectionStep(*ref, m_world, m_static, dt, per_sample);
}

bool Fusion::magFieldUsable(double norm, double dip_rad, double dt, bool per_sample) {
    FusionState& st = state_;
    const FusionParams& p = params_;
    // Low-passed current norm and dip, compared with the reference field and with the candidate new field.
    if (!(st.mag_norm_lp > 0.0)) {
        st.mag_norm_lp = norm;
        st.mag_dip_lp_rad = dip_rad;
        st.mag_candidate_norm = norm;
        st.mag_candidate_dip_rad = dip_rad;
        st.mag_candidate_time_s = 0.0;
    } else {
        const double kc = per_sample ? coef_.k_mag_current : coef_.corr_k_mag_current;
        st.mag_norm_lp += kc * (norm - st.mag_norm_lp);
        st.mag_dip_lp_rad += kc * (dip_rad - st.mag_dip_lp_rad);
    }
    const bool have_ref = st.mag_ref_norm > 0.0;
    bool disturbed = !have_ref ||
                     std::abs(st.mag_norm_lp - st.mag_ref_norm) > p.mag_norm_threshold_rel * st.mag_ref_norm ||
                     std::abs(st.mag_dip_lp_rad - st.mag_ref_dip_rad) > p.mag_dip_threshold_rad;

    const double kr = per_sample ? coef_.k_mag_ref : coef_.corr_k_mag_ref;
    if (std::abs(st.mag_norm_lp - st.mag_candidate_norm) < p.mag_norm_threshold_rel * st.mag_candidate_norm &&
        std::abs(st.mag_dip_lp_rad - st.mag_candidate_dip_rad) < p.mag_dip_threshold_rad) {
        st.mag_candidate_norm += kr * (st.mag_norm_lp - st.mag_candidate_norm);
        st.mag_candidate_dip_rad += kr * (st.mag_dip_lp_rad - st.mag_candidate_dip_rad);
        // A new field counts as steady only while the head moves (a still head sees any field as steady); the
        // very first field is taken from the first seconds, moving or not.
        if (!have_ref || omega_imu_.norm() >= p.mag_new_min_gyro_rad_s) st.mag_candidate_time_s += dt;
    } else {
        st.mag_candidate_norm = st.mag_norm_lp;
        st.mag_candidate_dip_rad = st.mag_dip_lp_rad;
        st.mag_candidate_time_s = 0.0;
    }
    if (disturbed) {
        const bool accept = have_ref ? (st.mag_candidate_time_s >= p.mag_new_time_s ||
                                        (st.mag_reject_time_s >= p.mag_max_rejection_time_s &&
                                         st.mag_candidate_time_s >= p.mag_new_first_time_s))
                                     : st.mag_candidate_time_s >= p.mag_new_first_time_s;
        if (accept) {
            st.mag_ref_norm = st.mag_candidate_norm;
            st.mag_ref_dip_rad = st.mag_candidate_dip_rad;
            st.mag_reject_time_s = 0.0;
            ++diag_.mag_fields_accepted;
            // A re-accepted (different) field is steady and undisturbed now, so its horizontal direction is north:
            // the references start again from it and the heading is found again with the 1/n gains (as VQF does,
            // a start in a disturbed field is then corrected; the display takes it through its bound).
            if (have_ref) {
                st.mag_references.clear();
                st.mag_north_defined = false;
                refindHeading();
            }
            resetYawResidual();
            disturbed = false;
            st.mag_clear_time_s = p.mag_recover_time_s;  // a steady field: usable at once
        }
    }
    diag_.mag_disturbed = disturbed;
    st.mag_disturbed = disturbed;
    if (disturbed) {
        // The timers leak rather than restart: a field that flickers across the tests now and then keeps most of
        // its undisturbed time, a field disturbed most of the time keeps none.
        st.mag_reject_time_s += dt;
        st.mag_clear_time_s = std::max(0.0, st.mag_clear_time_s - dt);
        st.mag_episode_s += dt;
        return false;
    }
    st.mag_reject_time_s = std::max(0.0, st.mag_reject_time_s - dt);
    // Hysteresis: the field must stay undisturbed for mag_recover_time_s after a disturbance.
    if (st.mag_clear_time_s < p.mag_recover_time_s) {
        st.mag_clear_time_s += dt;
        st.mag_episode_s += dt;
        if (st.mag_clear_time_s >= p.mag_recover_time_s && st.mag_episode_s >= p.mag_reconverge_after_s) {
            refindHeading();  // after a long disturbance the gyro alone has carried the heading
        }
        return false;
    }
    st.mag_episode_s = 0.0;
    st.mag_ref_norm += kr * (st.mag_norm_lp - st.mag_ref_norm);
    st.mag_ref_dip_rad += kr * (st.mag_dip_lp_rad - st.mag_ref_dip_rad);
    return true;
}

MagReference* Fusion::magReferenceFor(const Eigen::Vector3d& m_world) {
    FusionState& st = state_;
    const FusionParams& p = params_;
    // Reference point near the current orientation (eq. 11); a new one where none is near.
    MagReference* ref = nullptr;
    if (p.yaw_reference_radius_rad >= kPi) {
        if (!st.mag_references.empty()) ref = &st.mag_references.front();
    } else {
        double best = p.yaw_reference_radius_rad;
        for (MagReference& r : st.mag_references) {
            const double d = angleBetween(r.world_from_imu, st.world_from_imu);
            if (d <= best) {
                best = d;
                ref = &r;
            }
        }
    }
    if (!ref) {
        if (static_cast<int>(st.mag_references.size()) >= std::max(1, p.yaw_max_references)) return nullptr;
        MagReference r;
        r.world_from_imu = st.world_from_imu;
        // The first reference of the first field is magnetic north (shifted by recenterYaw); later ones keep
        // the heading the gyro has now (paper: true north is irrelevant, references are consistent with each
        // other).
        r.heading_rad = st.mag_north_defined ? headingOf(m_world) : st.heading_offset_rad;
        r.heading_sin = std::sin(r.heading_rad);
        r.heading_cos = std::cos(r.heading_rad);
        // Only the very first north is the frame's choice; a north taken again (a new offset) is a correction.
        if (!st.mag_north_defined && !st.north_sums_ready) {
            st.mag_north_finding = true;
            st.north_readings = 0;
            st.north_sum_r.setZero();
            st.north_sum_rm.setZero();
            st.north_booked_rad = 0.0;
            st.north_ref_heading_rad = r.heading_rad;
        }
        st.mag_north_defined = true;
        if (st.mag_references.empty()) st.mag_north_taken_s = st.run_time_s;
        st.mag_references.push_back(r);
        ref = &st.mag_references.back();
    }
    return ref;
}

void Fusion::headingCorrectionStep(MagReference& ref, const Eigen::Vector3d& m_world, const Eigen::Vector3d& m_static,
                                   double dt, bool per_sample) {
    FusionState& st = state_;
    const FusionParams& p = params_;
    // err = heading - ref heading, as the angle between the horizontal field and the reference direction.
    const double hx = m_world.x() * ref.heading_cos - (-m_world.z()) * ref.heading_sin;  // sin(err) * |h|
    const double hy = (-m_world.z()) * ref.heading_cos + m_world.x() * ref.heading_sin;  // cos(err) * |h|
    const double err = smallAtan2(hx, hy);
    diag_.yaw_error_rad = err;
    // The start-up heading is taken from readings while the head is slow (< mag_new_min_gyro_rad_s), unless the
    // on-line offset is in use: with an uncalibrated offset the heading a reading gives changes with orientation,
    // and the large 1/n gains would follow it around while the head turns.
    // (For its first mag_startup_slow_readings readings, and at most mag_startup_slow_max_s after north is taken, so
    // a head that is never slow is not left without a heading; then the 1/n mean goes on with every reading.)
    if (st.mag_init_k > 0.0 && ref.score < p.mag_startup_slow_readings && !st.mag_online_applied &&
        !st.mag_startup_done && omega_imu_.norm() >= p.mag_new_min_gyro_rad_s &&
        st.run_time_s - st.mag_north_taken_s < p.mag_startup_slow_max_s) {
        ++diag_.mag_rejected;
        return;
    }
    ++ref.score;
    ++diag_.mag_used;
    // Eq. (12): alpha_2 = dt / mag_tau_s, faster (1/n) while the initial heading is being found.
    double k = per_sample ? coef_.k_mag : (p.mag_tau_s > 0.0 ? std::min(1.0, dt / p.mag_tau_s) : 1.0);
    if (st.mag_init_k > 0.0) {
        // 1/n: the heading offset is the mean of the errors seen so far, until alpha_2 takes over.
        const double k_base = k;
        k = std::max(k, st.mag_init_k);
        st.mag_init_k = st.mag_init_k / (st.mag_init_k + 1.0);
        if (st.mag_init_k < k_base) {
            st.mag_init_k = 0.0;
            st.mag_startup_done = true;
        }
    }
    if (st.mag_north_finding) {
        // The first north: its readings' turn is the frame's (booked for the display), and their sums are kept to
        // book it again when the offset changes.
        diag_.yaw_north_rad += k * err;
        st.north_booked_rad += k * err;
        const Eigen::Matrix3d r_fit = (st.mag_fit_from_world * st.world_from_imu).toRotationMatrix();
        st.north_sum_r += r_fit;
        st.north_sum_rm += r_fit * m_static;
        if (++st.north_readings >= std::max(1, p.mag_north_readings)) {
            st.mag_north_finding = false;
            st.north_sums_ready = true;
        }
    }
    // The bias about up only from a field the model explains (else the heading a reading gives changes with the
    // orientation, which would read as drift).
    if (!diag_.reacquiring && (st.mag_model_fits || !p.mag_online_hard_iron)) {
        yawResidualStep(err, st.world_from_imu.conjugate() * kUpWorld, dt);
    } else if (st.yaw_eu_prev_valid || st.yaw_eu_n > 0) {
        resetYawResidual();
    }
    st.yaw_field_world = yawRotation(k * err) * m_world;
    st.yaw_corr_sum_rad += k * err;
    diag_.yaw_correction_rad = k * err;
    const Eigen::Quaterniond corr = yawRotation(k * err);
    // Both about up, so they commute; mag_fit_from_world is a product of yaw rotations (its x and z exact zeros).
    // Not a re-acquisition's turn: that is the head's turn the gyro did not see while no samples came, not a
    // correction of the estimate, so the world-to-fit map stays as it was and the on-line fit's readings after the
    // gap agree with those before it (with the turn booked the window's model stopped fitting for its whole length,
    // and the bias about up went unlearned after every reconnect).
    if (!diag_.reacquiring) st.mag_fit_from_world = yawTimes(st.mag_fit_from_world, corr.conjugate());
    rotateWorldYaw(corr);
}

void Fusion::recenterYaw() {
    const Eigen::Quaterniond& q = state_.world_from_imu;
    const double yaw = 2.0 * std::atan2(q.y(), q.w());
    if (!std::isfinite(yaw)) return;
    const Eigen::Quaterniond corr = yawRotation(-yaw);
    rotateWorld(corr);
    state_.mag_fit_from_world = (state_.mag_fit_from_world * corr.conjugate()).normalized();
    // Headings measured from -Z decrease by the rotation angle: rotating by -yaw adds yaw.
    state_.heading_offset_rad = wrapPi(state_.heading_offset_rad + yaw);
    for (MagReference& ref : state_.mag_references) {
        ref.heading_rad = wrapPi(ref.heading_rad + yaw);
        ref.heading_sin = std::sin(ref.heading_rad);
        ref.heading_cos = std::cos(ref.heading_rad);
        ref.world_from_imu = (corr * ref.world_from_imu).normalized();
    }
}

}  // namespace riftlab::tracker
