#include "tracker/calibration/mag_calibration.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>

#include "tracker/math.hpp"

namespace riftlab::tracker::calibration {

Expected<EllipsoidFitResult> fitEllipsoid(const std::vector<Eigen::Vector3d>& samples) {
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(samples.size());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& s : samples) {
        if (s.allFinite()) {
            pts.push_back(s);
            mean += s;
        }
    }
    if (pts.size() < 9) {
        return makeError(ErrorCode::kInvalidArgument,
                         "ellipsoid fit: needs at least 9 finite samples, got " + std::to_string(pts.size()));
    }
    mean /= static_cast<double>(pts.size());
    double scale = 0.0;  // centre and scale the data for conditioning
    for (const auto& p : pts) scale += (p - mean).norm();
    scale /= static_cast<double>(pts.size());
    if (!(scale > 0.0)) return makeError(ErrorCode::kInvalidArgument, "ellipsoid fit: all samples are equal");

    // a x^2 + b y^2 + c z^2 + 2f yz + 2g xz + 2h xy + 2p x + 2q y + 2r z = 1
    Eigen::MatrixXd d(static_cast<long>(pts.size()), 9);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const Eigen::Vector3d u = (pts[i] - mean) / scale;
        d.row(static_cast<long>(i)) << u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), 2 * u.y() * u.z(),
            2 * u.x() * u.z(), 2 * u.x() * u.y(), 2 * u.x(), 2 * u.y(), 2 * u.z();
    }
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(d.rows());
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(d);
    if (qr.rank() < 9) {
        return makeError(ErrorCode::kInvalidArgument,
                         "ellipsoid fit: the samples do not span an ellipsoid (rotate the sensor in all directions)");
    }
    const Eigen::VectorXd v = qr.solve(ones);
    Eigen::Matrix3d m;
    m << v(0), v(5), v(4), v(5), v(1), v(3), v(4), v(3), v(2);
    const Eigen::Vector3d lin(v(6), v(7), v(8));
    const Eigen::Vector3d centre_u = -m.ldlt().solve(lin);
    const double s = 1.0 + centre_u.dot(m * centre_u);
    if (!(s > 0.0) || !centre_u.allFinite()) {
        return makeError(ErrorCode::kInvalidArgument, "ellipsoid fit: the fitted quadric is not an ellipsoid");
    }
    const Eigen::Matrix3d shape = m / s;  // (u - c)^T shape (u - c) = 1
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(shape);
    if (es.info() != Eigen::Success || es.eigenvalues().minCoeff() <= 0.0) {
        return makeError(ErrorCode::kInvalidArgument, "ellipsoid fit: the fitted quadric is not an ellipsoid");
    }
    const Eigen::Vector3d ev = es.eigenvalues();
    // Radii in the original unit are scale / sqrt(ev); keep the geometric mean radius.
    const double radius = scale / std::cbrt(std::sqrt(ev(0) * ev(1) * ev(2)));
    const Eigen::Matrix3d sqrt_shape = es.eigenvectors() * ev.cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
    EllipsoidFitResult r;
    r.radius = radius;
    r.calibration.hard_iron = mean + scale * centre_u;
    r.calibration.soft_iron = sqrt_shape * (radius / scale);
    double sq = 0.0;
    for (const auto& p : pts) {
        const double e = r.calibration.apply(p).norm() / radius - 1.0;
        sq += e * e;
    }
    r.rms_residual_rel = std::sqrt(sq / static_cast<double>(pts.size()));
    return r;
}

std::optional<Eigen::Vector3d> sphereCenterFrom4(const std::array<Eigen::Vector3d, 4>& p) {
    // |p_i - c|^2 = r^2  =>  2 (p_i - p_0) . c = |p_i|^2 - |p_0|^2, i = 1..3.
    Eigen::Matrix3d a;
    Eigen::Vector3d b;
    for (int i = 1; i < 4; ++i) {
        a.row(i - 1) = 2.0 * (p[static_cast<std::size_t>(i)] - p[0]).transpose();
        b(i - 1) = p[static_cast<std::size_t>(i)].squaredNorm() - p[0].squaredNorm();
    }
    const double size = (p[1] - p[0]).norm() * (p[2] - p[0]).norm() * (p[3] - p[0]).norm();
    const double det = a.determinant();
    if (!std::isfinite(det) || !(size > 0.0) || std::abs(det) < 1e-6 * 8.0 * size) return std::nullopt;
    const Eigen::Vector3d c = a.partialPivLu().solve(b);
    if (!c.allFinite()) return std::nullopt;
    return c;
}

bool FourPointCollector::add(const Eigen::Quaterniond& q, const Eigen::Vector3d& m) {
    if (!m.allFinite() || !q.coeffs().allFinite()) return false;
    const double norm = m.norm();
    if (!(norm > 0.0)) return false;
    const double min_sep = params_.min_separation_rel * norm;
    for (int i = 0; i < count_; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (angleBetween(q, q_[k]) <= params_.min_angle_rad || (m - m_[k]).norm() <= min_sep) return false;
    }
    if (count_ == 3) {
        const Eigen::Vector3d n = (m_[1] - m_[0]).cross(m_[2] - m_[0]);
        if (n.norm() <= 0.0 || std::abs((m - m_[0]).dot(n.normalized())) <= min_sep) return false;
    }
    q_[static_cast<std::size_t>(count_)] = q;
    m_[static_cast<std::size_t>(count_)] = m;
    if (++count_ < 4) return false;
    count_ = 0;
    const auto c = sphereCenterFrom4(m_);
    if (!c) return false;
    double mean_norm = 0.0;
    double mean_r = 0.0;
    for (const auto& p : m_) {
        mean_norm += p.norm() / 4.0;
        mean_r += (p - *c).norm() / 4.0;
    }
    // A centre far outside the data (noise on nearly coplanar points) is not a calibration.
    if (std::abs(mean_r - mean_norm) > params_.max_radius_change_rel * mean_norm + c->norm()) return false;
    if (c->norm() > 2.0 * mean_norm) return false;
    result_ = *c;
    ++fits_;
    return true;
}

}  // namespace riftlab::tracker::calibration
