// Bounded multi-producer queue between the device thread and the tracker: a mutex, a ring and a condition variable.
// When full, the oldest element is dropped and counted (a head tracker wants the newest data). Thread-safe.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

namespace riftlab::tracker::hid {

template <typename T>
class BoundedQueue {
public:
    explicit BoundedQueue(std::size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}

    // Appends; returns the number of old elements dropped to make room.
    std::size_t push(const T& v) {
        std::size_t dropped = 0;
        {
            std::lock_guard<std::mutex> lock(m_);
            while (q_.size() >= capacity_) {
                q_.pop_front();
                ++dropped;
            }
            q_.push_back(v);
            overruns_ += static_cast<std::int64_t>(dropped);
        }
        cv_.notify_one();
        return dropped;
    }

    // Moves everything queued into out (appended); returns how many.
    std::size_t drain(std::vector<T>& out) {
        std::lock_guard<std::mutex> lock(m_);
        const std::size_t n = q_.size();
        out.insert(out.end(), q_.begin(), q_.end());
        q_.clear();
        return n;
    }

    // Blocks up to timeout_s (real time) until something is queued; true when not empty.
    bool waitNotEmpty(double timeout_s) {
        std::unique_lock<std::mutex> lock(m_);
        return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return !q_.empty() || woken_; }) &&
               !q_.empty();
    }
    void wake() {
        {
            std::lock_guard<std::mutex> lock(m_);
            woken_ = true;
        }
        cv_.notify_all();
    }

    std::int64_t overruns() const {
        std::lock_guard<std::mutex> lock(m_);
        return overruns_;
    }
    std::size_t size() const {
        std::lock_guard<std::mutex> lock(m_);
        return q_.size();
    }
    std::size_t capacity() const { return capacity_; }

private:
    const std::size_t capacity_;
    mutable std::mutex m_;
    std::condition_variable cv_;
    std::deque<T> q_;
    std::int64_t overruns_ = 0;
    bool woken_ = false;
};

}  // namespace riftlab::tracker::hid
