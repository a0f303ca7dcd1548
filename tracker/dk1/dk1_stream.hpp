// DK1 sensor stream: input reports (bytes plus host arrival time) to timed ImuSamples. Unwraps the 16-bit ms
// timestamp, detects lost samples (the gap beyond the previous report's count) and hands their time to the tracker,
// gives the averaged slot its longer span, drops the firmware's zero-filled slot after a 254-sample reset, and maps
// device time to the host clock. Pure: no clock is read; times are arguments. Frames: imu; units SI, t in s.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tracker/dk1/clock_filter.hpp"
#include "tracker/dk1/dk1_protocol.hpp"
#include "tracker/imu_sample.hpp"

namespace riftlab::tracker::dk1 {

enum class SampleKind : std::uint8_t {
    kMeasured,  // one raw 1 ms sample
    kAveraged,  // slot 0 of a report with count > 3: the mean over span_ms ticks
    kBridged,   // not measured: stands for lost samples so the tracker integrates over the gap (see StreamParams)
};

struct Dk1Sample {
    ImuSample sample;  // t_s on the tracker timeline (end of the span), host_t_s from the clock filter
    SampleKind kind = SampleKind::kMeasured;
    int span_ms = 1;              // ms covered by this sample (integration interval ending at t_s)
    int mean_of_ms = 1;           // its values are the mean over this many ticks (an averaged slot), else 1
    int mean_end_ms = 0;          // that mean's last tick is this many ms after t_s (split averaged slots), else 0
    int session = 0;              // connection number (0 for the first), bumped by beginSession()
    double arrival_host_s = 0.0;  // host time its report arrived, s
};

struct StreamParams {
    // Gaps up to this length are bridged by interpolating between the samples on both sides (trapezoid integration
    // of the rate); longer gaps by one sample with zero rate (hold): an interpolation over a long unknown stretch
    // is not better. s; 0.25
    double max_interpolated_gap_s = 0.25;
    bool bridge_gaps = true;  // emit kBridged samples for gaps; false: the next sample simply spans the gap
    // One sample per 1 ms tick: an averaged slot (count > 3) becomes count - 2 samples carrying the mean, and an
    // interpolated gap one linearly interpolated sample per lost tick, so the tracker keeps a regular 1 kHz stream
    // (its low-pass coefficients depend on dt: a long step is a transient). false: one sample spanning the ticks,
    // as the SDK does. true
    bool per_tick_samples = true;
    bool sensor_coordinates = false;  // the device ignored HMD mode (config bit 0x40 still set): remap on the host
    // Timestamp discontinuity: a report whose unwrapped delta (wraps chosen from the host's elapsed time) is
    // negative (the counter stepped back: a firmware reset without re-enumeration), or whose newest sample maps to
    // a host time later than its arrival by more than max(max_timestamp_lead_s, max_timestamp_lead_fraction * host
    // gap) (the device cannot be ahead of the host), is not read as lost ticks: the device timeline is re-anchored to
    // the host's elapsed time (through the clock filter), as a reconnect does, and counted. Device time behind the
    // host is not a discontinuity (read latency, queued reports). s; 0.5 and 1; 0.01
    double max_timestamp_lead_s = 0.5;
    double max_timestamp_lead_fraction = 0.01;
    ClockFilterParams clock;
};

struct StreamCounters {
    std::int64_t reports = 0;           // sensor reports accepted
    std::int64_t rejected_reports = 0;  // malformed (short, oversize, wrong ID): see last_error
    std::int64_t samples = 0;           // measured + averaged samples delivered
    std::int64_t measured_ticks = 0;    // ticks covered by delivered samples (averaged count span_ms each)
    std::int64_t lost_samples = 0;      // ticks known to be missing (gaps, resets, corrupt slots)
    std::int64_t gaps = 0;              // gaps detected (each bridged by one kBridged sample)
    std::int64_t corrupt_slots = 0;     // zero-filled or otherwise impossible slots dropped
    std::int64_t overlap_samples = 0;   // ticks at or before the last delivered one, dropped (whole samples, or the
                                        // older ticks of an averaged slot)
    std::int64_t sessions = 0;          // sessions seen (first report and each reconnect)
    std::int64_t wraps = 0;             // 16-bit timestamp wraps
    std::int64_t timestamp_discontinuities = 0;  // steps back / leads over the host clock, re-anchored (StreamParams)
    DecodeError last_error = DecodeError::kEmpty;
};

// Full tick delta from prev to cur on the 16-bit 1 kHz timestamp, choosing the number of 65.536 s wraps that best
// matches the host's elapsed time (ms, >= 0). Without a host hint (negative) it assumes less than one wrap.
std::int64_t unwrapDeltaMs(std::uint16_t prev, std::uint16_t cur, double host_elapsed_ms);

class Dk1StreamDecoder {
public:
    explicit Dk1StreamDecoder(const StreamParams& params = {});
    void setParams(const StreamParams& params);
    const StreamParams& params() const { return params_; }

    // One input report as hid_read returned it (report ID first), arriving at host time arrival_host_s (s). Appends
    // the decoded samples in time order. Returns false (and counts it) for a report that is not a valid report 1.
    bool addReport(std::span<const std::uint8_t> bytes, double arrival_host_s, std::vector<Dk1Sample>& out);
    // The device was reopened (replug, firmware restart): its timestamps restart. The next report is placed on the
    // tracker timeline from the host clock, on the same 1 ms lattice, and the gap is bridged. A timestamp
    // discontinuity within a session (see StreamParams) is placed the same way, without a new session number.
    void beginSession();

    const StreamCounters& counters() const { return counters_; }
    const DeviceClockFilter& clock() const { return clock_; }
    // Tracker time of the last delivered sample, s (NaN before the first).
    double lastTimeS() const;

private:
    void emitGap(std::int64_t lost, const ImuSample& next, std::int64_t next_ms, double arrival,
                 std::vector<Dk1Sample>& out);

    StreamParams params_;
    StreamCounters counters_;
    DeviceClockFilter clock_;
    bool have_session_ = false;  // a report of the current session was seen
    bool ever_ = false;          // any sample was delivered
    int session_ = 0;
    std::uint16_t last_ts_ = 0;
    int last_count_ = 0;
    std::int64_t last_oldest_local_ms_ = 0;  // session-local unwrapped tick of the last report's oldest sample
    double last_arrival_s_ = 0.0;
    std::int64_t offset_ms_ = 0;  // tracker ms = session-local ms + offset_ms_
    std::int64_t last_ms_ = 0;    // tracker ms of the last delivered sample
    ImuSample last_sample_;
};

}  // namespace riftlab::tracker::dk1
