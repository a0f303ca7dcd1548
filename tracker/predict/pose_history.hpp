// Timestamped orientation history (a ring buffer, Monado m_relation_history style) that answers "orientation at
// time t" for any t: exact on a sample, slerp between two samples, constant-rate extrapolation past either end.
// Frames: world_from_head; angular velocity in the head frame. Units: s, rad/s. Pure, no clock inside.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace riftlab::tracker {

enum class PoseStatus {
    kInvalid,       // empty history, or a non-finite query time
    kExact,         // t is the time of a stored sample (within 1 ns)
    kInterpolated,  // between two stored samples: slerp of orientation, lerp of angular velocity
    kPredicted,     // after the newest sample: extrapolated at the newest angular velocity
    kBeforeStart,   // before the oldest sample: extrapolated backwards at the oldest angular velocity
};

const char* poseStatusName(PoseStatus status);

struct PoseEntry {
    double t_s = 0.0;                                                     // s
    Eigen::Quaterniond world_from_head = Eigen::Quaterniond::Identity();  // unit
    Eigen::Vector3d omega_head = Eigen::Vector3d::Zero();                 // rad/s, head frame
};

struct PoseQuery {
    PoseStatus status = PoseStatus::kInvalid;
    PoseEntry pose;  // pose.t_s is the query time
};

class PoseHistory {
public:
    // capacity: entries kept (4096: about 4 s at 1 kHz); at least 2.
    explicit PoseHistory(std::size_t capacity = 4096);

    // Appends a pose. Returns false (and stores nothing) when t_s is not after the newest entry, or when a value
    // is not finite; rejectedCount() counts those.
    bool push(const PoseEntry& entry);
    void clear();

    PoseQuery at(double t_s) const;

    std::size_t size() const { return size_; }
    std::size_t capacity() const { return buf_.size(); }
    bool empty() const { return size_ == 0; }
    // i = 0 is the oldest entry; requires i < size().
    const PoseEntry& entry(std::size_t i) const { return buf_[(head_ + i) % buf_.size()]; }
    const PoseEntry& newest() const { return entry(size_ - 1); }
    const PoseEntry& oldest() const { return entry(0); }
    long rejectedCount() const { return rejected_; }

private:
    std::vector<PoseEntry> buf_;
    std::size_t head_ = 0;  // index of the oldest entry
    std::size_t size_ = 0;
    long rejected_ = 0;
};

}  // namespace riftlab::tracker
