// Rotation helpers on unit quaternions (Eigen, Hamilton convention, q maps vectors of the local frame into the
// reference frame). Angles in rad. Pure functions; the paper's q(v, theta) is quatFromAxisAngle.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

namespace riftlab::tracker {

// Paper eq. (1): rotation of theta rad about the unit axis v.
inline Eigen::Quaterniond quatFromAxisAngle(const Eigen::Vector3d& unit_axis, double theta) {
    const double h = 0.5 * theta;
    const double s = std::sin(h);
    return Eigen::Quaterniond(std::cos(h), unit_axis.x() * s, unit_axis.y() * s, unit_axis.z() * s);
}

// exp map: rotation vector (axis * angle, rad) to unit quaternion; exact for any angle, stable near zero.
inline Eigen::Quaterniond quatFromRotationVector(const Eigen::Vector3d& rv) {
    const double theta = rv.norm();
    const double h = 0.5 * theta;
    // sin(h)/theta with a Taylor series near zero (relative error < 1e-16 below 1e-4 rad).
    const double k = theta < 1e-4 ? 0.5 - theta * theta / 48.0 : std::sin(h) / theta;
    return Eigen::Quaterniond(std::cos(h), rv.x() * k, rv.y() * k, rv.z() * k);
}

// log map: unit quaternion to rotation vector with angle in [0, pi] (q and -q give the same result).
inline Eigen::Vector3d rotationVectorFromQuat(const Eigen::Quaterniond& q_in) {
    Eigen::Quaterniond q = q_in;
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    const Eigen::Vector3d v = q.vec();
    const double s = v.norm();
    if (s < 1e-12) return 2.0 * v;  // first order; exact to rounding at this size
    const double theta = 2.0 * std::atan2(s, q.w());
    return v * (theta / s);
}

// Angle of the rotation a^-1 * b, rad in [0, pi]; q and -q count as the same rotation.
inline double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
    const double d = std::abs(a.coeffs().dot(b.coeffs()));
    return 2.0 * std::acos(std::min(1.0, d / (a.norm() * b.norm())));
}

// Angle of the rotation q, rad in [0, pi], accurate for tiny angles too (atan2 of the vector part, not acos of w).
inline double rotationAngle(const Eigen::Quaterniond& q) { return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())); }

// The same rotation with w >= 0, for stable printing and comparison.
inline Eigen::Quaterniond canonical(const Eigen::Quaterniond& q) {
    return q.w() < 0.0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

// Skew-symmetric matrix with hat(a) * b = a x b.
inline Eigen::Matrix3d hat(const Eigen::Vector3d& a) {
    Eigen::Matrix3d m;
    m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    return m;
}

inline bool isFinite(const Eigen::Quaterniond& q) { return q.coeffs().allFinite(); }

// A rotation about a horizontal axis (world up = +Y), given as the quaternion (w, x, 0, z), applied to vectors by its
// rotation matrix R = I + k (w [u]x + [u]x^2), u = (x, 0, z), k = 2 / (w^2 + x^2 + z^2). Only the entries that are not
// exact zeros are kept and summed in the order of Eigen's toRotationMatrix() and 3 x 3 product: about half the work
// of the general product, for the tilt correction that turns the filter's world-frame states.
struct HorizontalAxisRotation {
    double r00 = 1.0, r11 = 1.0, r22 = 1.0;  // the diagonal
    double twx = 0.0, twz = 0.0, txz = 0.0;  // k w x, k w z, k x z: R(2,1), R(1,0), R(0,2) = R(2,0)

    // k = 2 for a unit quaternion; the caller passes 2 / (w^2 + x^2 + z^2) for one of another norm (no square root).
    static HorizontalAxisRotation fromQuaternion(double w, double x, double z, double k = 2.0) {
        const double kx = k * x;
        const double kz = k * z;
        const double txx = kx * x;
        const double tzz = kz * z;
        HorizontalAxisRotation r;
        r.r00 = 1.0 - tzz;
        r.r11 = 1.0 - (txx + tzz);
        r.r22 = 1.0 - txx;
        r.twx = kx * w;
        r.twz = kz * w;
        r.txz = kz * x;
        return r;
    }

    Eigen::Vector3d operator*(const Eigen::Vector3d& v) const {
        const double x = v.x();
        const double y = v.y();
        const double z = v.z();
        return Eigen::Vector3d((r00 * x - twz * y) + txz * z, (twz * x + r11 * y) - twx * z,
                               txz * x + (twx * y + r22 * z));
    }
};

}  // namespace riftlab::tracker
