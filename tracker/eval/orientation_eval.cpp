#include "tracker/eval/orientation_eval.hpp"

#include <algorithm>
#include <cmath>

#include "tracker/units.hpp"

namespace riftlab::tracker::eval {

FusionParams paramsForCorrection(Correction c, FusionParams base) {
    base.tilt_enabled = c != Correction::kNone;
    base.mag_enabled = c == Correction::kTiltYaw;
    if (c == Correction::kNone) {
        base.rest_bias_enabled = false;
    }
    return base;
}

OrientationErrors orientationErrorsFromErrorQuats(const std::vector<Eigen::Quaterniond>& q_err,
                                                  const std::vector<Eigen::Quaterniond>* offset_fit) {
    OrientationErrors e;
    if (q_err.empty()) {
        const double nan = std::nan("");
        return OrientationErrors{nan, nan, nan, nan, nan, 0};
    }
    double st = 0, sh = 0, si = 0, ss = 0, sc = 0;
    for (const Eigen::Quaterniond& q : q_err) {
        const double w = q.w(), z = q.z();
        const double total = 2.0 * std::acos(std::min(1.0, std::abs(w)));
        const double heading = 2.0 * std::atan(std::abs(w) > 0.0 ? std::abs(z / w) : 1e300);
        const double incl = 2.0 * std::acos(std::min(1.0, std::sqrt(w * w + z * z)));
        st += total * total;
        sh += heading * heading;
        si += incl * incl;
    }
    const std::vector<Eigen::Quaterniond>& fit = offset_fit && !offset_fit->empty() ? *offset_fit : q_err;
    for (const Eigen::Quaterniond& q : fit) {
        const double h = 2.0 * std::atan2(q.z(), q.w());
        ss += std::sin(h);
        sc += std::cos(h);
    }
    const double n = static_cast<double>(q_err.size());
    const double offset = std::atan2(ss, sc);
    const Eigen::Quaterniond unrot(std::cos(-0.5 * offset), 0.0, 0.0, std::sin(-0.5 * offset));
    double sa = 0;
    for (const Eigen::Quaterniond& q : q_err) {
        const double w = (unrot * q).w();
        const double total = 2.0 * std::acos(std::min(1.0, std::abs(w)));
        sa += total * total;
    }
    e.total_deg = std::sqrt(st / n) * kRadToDeg;
    e.heading_deg = std::sqrt(sh / n) * kRadToDeg;
    e.inclination_deg = std::sqrt(si / n) * kRadToDeg;
    e.total_heading_aligned_deg = std::sqrt(sa / n) * kRadToDeg;
    e.heading_offset_deg = offset * kRadToDeg;
    e.samples = static_cast<long>(q_err.size());
    return e;
}

std::vector<float> headingAlignedAnglesDeg(const std::vector<Eigen::Quaterniond>& q_err,
                                           const std::vector<Eigen::Quaterniond>& fit_in) {
    const std::vector<Eigen::Quaterniond>& fit = fit_in.empty() ? q_err : fit_in;
    double ss = 0, sc = 0;
    for (const Eigen::Quaterniond& q : fit) {
        const double h = 2.0 * std::atan2(q.z(), q.w());
        ss += std::sin(h);
        sc += std::cos(h);
    }
    const double offset = std::atan2(ss, sc);
    const Eigen::Quaterniond unrot(std::cos(-0.5 * offset), 0.0, 0.0, std::sin(-0.5 * offset));
    std::vector<float> out;
    out.reserve(q_err.size());
    for (const Eigen::Quaterniond& q : q_err) {
        const double w = (unrot * q).w();
        out.push_back(static_cast<float>(2.0 * std::acos(std::min(1.0, std::abs(w))) * kRadToDeg));
    }
    return out;
}

OrientationErrors meanErrors(const std::vector<OrientationErrors>& per_file) {
    OrientationErrors m;
    if (per_file.empty()) return m;
    for (const OrientationErrors& e : per_file) {
        m.total_deg += e.total_deg;
        m.heading_deg += e.heading_deg;
        m.inclination_deg += e.inclination_deg;
        m.total_heading_aligned_deg += e.total_heading_aligned_deg;
        m.heading_offset_deg += e.heading_offset_deg;
        m.samples += e.samples;
    }
    const double n = static_cast<double>(per_file.size());
    m.total_deg /= n;
    m.heading_deg /= n;
    m.inclination_deg /= n;
    m.total_heading_aligned_deg /= n;
    m.heading_offset_deg /= n;
    return m;
}

}  // namespace riftlab::tracker::eval
