// Device-to-host clock filter: maps DK1 device time (s, on the tracker timeline) to the host clock (s), following
// the device crystal's drift and ignoring USB and scheduling jitter. Pure: observations and times are arguments.
#pragma once

#include <deque>
#include <limits>

namespace riftlab::tracker::dk1 {

struct ClockFilterParams {
    double window_s = 0.5;    // s; each window keeps its minimum host-minus-device offset (jitter only adds delay)
    int windows = 20;         // minima in the drift line fit (10 s at the defaults)
    double max_drift = 1e-3;  // s/s, clamp of the fitted drift (crystals are ~1e-5..1e-4)
};

struct ClockFilterState {
    double offset_s = std::numeric_limits<double>::quiet_NaN();  // host - device at the newest observation, s
    double drift = 0.0;                                          // s/s, d(offset)/d(device time)
    long observations = 0;
    int windows_used = 0;  // closed windows in the fit
};

class DeviceClockFilter {
public:
    explicit DeviceClockFilter(const ClockFilterParams& params = {}) : params_(params) {}
    void setParams(const ClockFilterParams& params) {
        params_ = params;
        reset();
    }
    void reset();

    // One report: device time of its newest sample and the host time it arrived. Device times must not go back.
    void addObservation(double device_t_s, double host_arrival_s);
    // Host time of a device time; NaN before the first observation.
    double hostTime(double device_t_s) const;
    // host - device at device_t_s, s (NaN before the first observation).
    double offsetAt(double device_t_s) const;
    const ClockFilterState& state() const { return state_; }

private:
    struct Window {
        double t_s;
        double min_offset_s;
    };
    void refit();

    ClockFilterParams params_;
    ClockFilterState state_;
    std::deque<Window> closed_;
    double window_start_s_ = std::numeric_limits<double>::quiet_NaN();
    Window current_{0.0, std::numeric_limits<double>::infinity()};
    double fit_t_ref_s_ = 0.0;  // the fit is offset(t) = fit_a_ + fit_b_ (t - fit_t_ref_s_)
    double fit_a_ = 0.0;
    double fit_b_ = 0.0;
    double last_t_s_ = 0.0;
};

}  // namespace riftlab::tracker::dk1
