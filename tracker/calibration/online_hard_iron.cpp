#include "tracker/calibration/online_hard_iron.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace riftlab::tracker::calibration {

void addOnlineHardIron(OnlineHardIronState& st, const OnlineHardIronParams& p, const Eigen::Quaterniond& world_from_imu,
                       const Eigen::Vector3d& y, double dt) {
    if (!(dt > 0.0) || !y.allFinite()) return;
    if (dt != st.last_dt || p.tau_s != st.last_tau_s) {
        st.last_dt = dt;
        st.last_tau_s = p.tau_s;
        st.last_keep = p.tau_s > 0.0 ? std::exp(-dt / p.tau_s) : 0.0;
    }
    const double keep = st.last_keep;
    const Eigen::Matrix3d r = world_from_imu.toRotationMatrix();
    // Each reading weighs dt, so the window is tau_s seconds whatever the reading rate.
    st.weight = keep * st.weight + dt;
    st.sum_r = keep * st.sum_r + dt * r;
    st.sum_ry = keep * st.sum_ry + dt * (r * y);
    st.sum_y = keep * st.sum_y + dt * y;
    st.sum_yy = keep * st.sum_yy + dt * y.squaredNorm();
    st.time_s += dt;
}

OnlineHardIronEstimate solveOnlineHardIron(const OnlineHardIronState& st, const OnlineHardIronParams& p,
                                           const Eigen::Vector3d& prior) {
    OnlineHardIronEstimate e;
    e.hard_iron_imu = prior;
    const double s = st.weight;
    if (!(s > 0.0)) return e;
    // Normal equations [s I, M; M^T, s I] [m; b] = [u; v], M = sum w R. Eliminating m = (u - M b) / s leaves
    // C b = v - M^T u / s with C = s I - M^T M / s (positive semi-definite; zero without rotation).
    const Eigen::Matrix3d& m = st.sum_r;
    const Eigen::Matrix3d c = s * Eigen::Matrix3d::Identity() - m.transpose() * m / s;
    const Eigen::Vector3d rhs = st.sum_y - m.transpose() * st.sum_ry / s;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(c / s, Eigen::EigenvaluesOnly);  // closed form for 3 x 3 (no iterations)
    e.spread = eig.eigenvalues()(1);                   // ascending: the middle one (two axes of rotation)
    const Eigen::Matrix3d c_r = c + p.ridge * s * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d b = c_r.ldlt().solve(rhs + p.ridge * s * prior);
    // Weighted residual sum of |y - R^T m - b|^2 with m its best value for b, from the sums.
    const auto residualFor = [&](const Eigen::Vector3d& off, Eigen::Vector3d& field) {
        field = (st.sum_ry - m * off) / s;
        const double fit = field.dot(st.sum_ry) + off.dot(st.sum_y);
        const double model = s * field.squaredNorm() + 2.0 * field.dot(m * off) + s * off.squaredNorm();
        return std::max(0.0, st.sum_yy - 2.0 * fit + model);
    };
    Eigen::Vector3d field;
    const double residual = residualFor(b, field);
    Eigen::Vector3d prior_field;
    const double prior_residual = residualFor(prior, prior_field);
    const double field_norm = field.norm();
    if (!b.allFinite() || !(field_norm > 0.0)) return e;
    e.hard_iron_imu = b;
    e.field_world = field;
    e.residual_rel = std::sqrt(residual / s) / field_norm;
    e.prior_residual_rel = std::sqrt(prior_residual / s) / field_norm;
    const bool spread_ok =
        e.spread >= p.min_spread || (e.spread >= p.min_spread_misfit && e.prior_residual_rel > p.max_residual_rel &&
                                     e.prior_residual_rel > 2.0 * e.residual_rel);
    e.usable = st.time_s >= p.min_time_s && spread_ok && e.residual_rel <= p.max_residual_rel;
    return e;
}

}  // namespace riftlab::tracker::calibration
