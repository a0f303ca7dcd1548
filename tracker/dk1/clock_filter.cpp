#include "tracker/dk1/clock_filter.hpp"

#include <algorithm>
#include <cmath>

namespace riftlab::tracker::dk1 {

void DeviceClockFilter::reset() {
    state_ = ClockFilterState{};
    closed_.clear();
    window_start_s_ = std::numeric_limits<double>::quiet_NaN();
    current_ = Window{0.0, std::numeric_limits<double>::infinity()};
    fit_a_ = fit_b_ = fit_t_ref_s_ = last_t_s_ = 0.0;
}

void DeviceClockFilter::addObservation(double device_t_s, double host_arrival_s) {
    if (!std::isfinite(device_t_s) || !std::isfinite(host_arrival_s)) return;
    const double d = host_arrival_s - device_t_s;
    if (std::isnan(window_start_s_)) window_start_s_ = device_t_s;
    if (device_t_s - window_start_s_ >= params_.window_s && std::isfinite(current_.min_offset_s)) {
        closed_.push_back(current_);
        while (static_cast<int>(closed_.size()) > std::max(1, params_.windows)) closed_.pop_front();
        current_ = Window{0.0, std::numeric_limits<double>::infinity()};
        window_start_s_ = device_t_s;
        refit();
    }
    if (d < current_.min_offset_s) current_ = Window{device_t_s, d};
    last_t_s_ = device_t_s;
    ++state_.observations;
    state_.offset_s = offsetAt(device_t_s);
    state_.drift = fit_b_;
    state_.windows_used = static_cast<int>(closed_.size());
}

void DeviceClockFilter::refit() {
    const std::size_t n = closed_.size();
    if (n == 0) return;
    double mt = 0.0, mo = 0.0;
    for (const Window& w : closed_) {
        mt += w.t_s;
        mo += w.min_offset_s;
    }
    mt /= static_cast<double>(n);
    mo /= static_cast<double>(n);
    double stt = 0.0, sto = 0.0;
    for (const Window& w : closed_) {
        stt += (w.t_s - mt) * (w.t_s - mt);
        sto += (w.t_s - mt) * (w.min_offset_s - mo);
    }
    fit_t_ref_s_ = mt;
    fit_a_ = mo;
    fit_b_ = (n >= 3 && stt > 0.0) ? std::clamp(sto / stt, -params_.max_drift, params_.max_drift) : 0.0;
}

double DeviceClockFilter::offsetAt(double device_t_s) const {
    if (state_.observations == 0 && !std::isfinite(current_.min_offset_s))
        return std::numeric_limits<double>::quiet_NaN();
    if (closed_.empty()) return current_.min_offset_s;
    const double fit = fit_a_ + fit_b_ * (device_t_s - fit_t_ref_s_);
    // A fresh minimum below the line means the line is too high (e.g. the last windows were all delayed).
    return std::isfinite(current_.min_offset_s)
               ? std::min(fit, current_.min_offset_s + fit_b_ * (device_t_s - current_.t_s))
               : fit;
}

double DeviceClockFilter::hostTime(double device_t_s) const { return device_t_s + offsetAt(device_t_s); }

}  // namespace riftlab::tracker::dk1
