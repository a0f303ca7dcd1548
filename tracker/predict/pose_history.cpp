#include "tracker/predict/pose_history.hpp"

#include <algorithm>
#include <cmath>

#include "tracker/math.hpp"

namespace riftlab::tracker {

namespace {
constexpr double kExactTolS = 1e-9;

// Rotates `q` by the body-frame rate `omega_head` for dt_s seconds (negative dt goes backwards).
Eigen::Quaterniond extrapolate(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_head, double dt_s) {
    return (q * quatFromRotationVector(omega_head * dt_s)).normalized();
}
}  // namespace

const char* poseStatusName(PoseStatus status) {
    switch (status) {
        case PoseStatus::kInvalid:
            return "invalid";
        case PoseStatus::kExact:
            return "exact";
        case PoseStatus::kInterpolated:
            return "interpolated";
        case PoseStatus::kPredicted:
            return "predicted";
        case PoseStatus::kBeforeStart:
            return "before-start";
    }
    return "invalid";
}

PoseHistory::PoseHistory(std::size_t capacity) : buf_(std::max<std::size_t>(capacity, 2)) {}

bool PoseHistory::push(const PoseEntry& e) {
    if (!std::isfinite(e.t_s) || !e.world_from_head.coeffs().allFinite() || !e.omega_head.allFinite() ||
        (size_ > 0 && e.t_s <= newest().t_s)) {
        ++rejected_;
        return false;
    }
    PoseEntry stored = e;
    stored.world_from_head.normalize();
    if (size_ < buf_.size()) {
        buf_[(head_ + size_) % buf_.size()] = stored;
        ++size_;
    } else {
        buf_[head_] = stored;
        head_ = (head_ + 1) % buf_.size();
    }
    return true;
}

void PoseHistory::clear() {
    head_ = 0;
    size_ = 0;
}

PoseQuery PoseHistory::at(double t_s) const {
    PoseQuery r;
    r.pose.t_s = t_s;
    if (size_ == 0 || !std::isfinite(t_s)) return r;
    const PoseEntry& first = oldest();
    const PoseEntry& last = newest();
    if (std::abs(t_s - last.t_s) <= kExactTolS) {
        r.status = PoseStatus::kExact;
        r.pose = last;
        return r;
    }
    if (t_s > last.t_s) {
        r.status = PoseStatus::kPredicted;
        r.pose.world_from_head = extrapolate(last.world_from_head, last.omega_head, t_s - last.t_s);
        r.pose.omega_head = last.omega_head;
        return r;
    }
    if (t_s < first.t_s - kExactTolS) {
        r.status = PoseStatus::kBeforeStart;
        r.pose.world_from_head = extrapolate(first.world_from_head, first.omega_head, t_s - first.t_s);
        r.pose.omega_head = first.omega_head;
        return r;
    }
    // Binary search for the first entry with time >= t_s (entries are strictly increasing).
    std::size_t lo = 0, hi = size_ - 1;
    while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (entry(mid).t_s < t_s - kExactTolS)
            lo = mid + 1;
        else
            hi = mid;
    }
    const PoseEntry& b = entry(lo);
    if (std::abs(b.t_s - t_s) <= kExactTolS || lo == 0) {
        r.status = PoseStatus::kExact;
        r.pose = b;
        r.pose.t_s = t_s;
        return r;
    }
    const PoseEntry& a = entry(lo - 1);
    const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
    r.status = PoseStatus::kInterpolated;
    r.pose.world_from_head = a.world_from_head.slerp(u, b.world_from_head).normalized();
    r.pose.omega_head = (1.0 - u) * a.omega_head + u * b.omega_head;
    return r;
}

}  // namespace riftlab::tracker
