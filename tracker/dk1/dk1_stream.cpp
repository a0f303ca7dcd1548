#include "tracker/dk1/dk1_stream.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace riftlab::tracker::dk1 {

namespace {

// Sensor-coordinate mode remaps (x, y, z) -> (x, z, -y) in the firmware; undo it so the imu frame is HMD mode.
Eigen::Vector3d fromSensorCoordinates(const Eigen::Vector3d& s) { return Eigen::Vector3d(s.x(), -s.z(), s.y()); }

bool impossibleSlot(const Eigen::Vector3d& accel) {
    // The firmware's 254-sample reset zero-fills slot 0: an exactly zero specific force never happens under gravity.
    return accel.x() == 0.0 && accel.y() == 0.0 && accel.z() == 0.0;
}

}  // namespace

std::int64_t unwrapDeltaMs(std::uint16_t prev, std::uint16_t cur, double host_elapsed_ms) {
    const std::int64_t d = static_cast<std::uint16_t>(cur - prev);  // 0..65535
    if (!(host_elapsed_ms >= 0.0)) return d;
    const double wraps = std::round((host_elapsed_ms - static_cast<double>(d)) / 65536.0);
    return d + 65536 * static_cast<std::int64_t>(std::max(0.0, wraps));
}

Dk1StreamDecoder::Dk1StreamDecoder(const StreamParams& params) : params_(params), clock_(params.clock) {}

void Dk1StreamDecoder::setParams(const StreamParams& params) {
    params_ = params;
    clock_.setParams(params.clock);
}

void Dk1StreamDecoder::beginSession() {
    if (have_session_) ++session_;
    have_session_ = false;
}

double Dk1StreamDecoder::lastTimeS() const {
    return ever_ ? static_cast<double>(last_ms_) * 1e-3 : std::numeric_limits<double>::quiet_NaN();
}

void Dk1StreamDecoder::emitGap(std::int64_t lost, const ImuSample& next, std::int64_t next_ms, double arrival,
                               std::vector<Dk1Sample>& out) {
    counters_.lost_samples += lost;
    ++counters_.gaps;
    if (!params_.bridge_gaps || !ever_ || lost <= 0) return;
    const bool interpolate = static_cast<double>(lost) * 1e-3 <= params_.max_interpolated_gap_s;
    Dk1Sample b;
    b.kind = SampleKind::kBridged;
    b.session = session_;
    b.arrival_host_s = arrival;
    ImuSample& s = b.sample;
    s.mag_imu = next.mag_imu;  // the DK1 repeats mag readings anyway (220 Hz): the next real reading, held
    s.mag_valid = next.mag_valid;
    s.temperature_c = next.temperature_c;
    if (!interpolate || !params_.per_tick_samples) {
        // A gap of days (a host suspended with the device open) exceeds int's ms: the span saturates.
        b.span_ms = static_cast<int>(std::min<std::int64_t>(lost, std::numeric_limits<int>::max()));
        s.t_s = static_cast<double>(next_ms - 1) * 1e-3;
        s.gyro_imu =
            interpolate ? Eigen::Vector3d(0.5 * (last_sample_.gyro_imu + next.gyro_imu)) : Eigen::Vector3d::Zero();
        s.accel_imu = interpolate ? Eigen::Vector3d(0.5 * (last_sample_.accel_imu + next.accel_imu)) : next.accel_imu;
        s.host_t_s = clock_.hostTime(s.t_s);
        out.push_back(b);
        return;
    }
    // Linear between the last delivered sample (tick next_ms - lost - 1) and the next one (tick next_ms).
    for (std::int64_t k = 1; k <= lost; ++k) {
        const double w = static_cast<double>(k) / static_cast<double>(lost + 1);
        s.t_s = static_cast<double>(next_ms - lost - 1 + k) * 1e-3;
        s.gyro_imu = (1.0 - w) * last_sample_.gyro_imu + w * next.gyro_imu;
        s.accel_imu = (1.0 - w) * last_sample_.accel_imu + w * next.accel_imu;
        s.host_t_s = clock_.hostTime(s.t_s);
        out.push_back(b);
    }
}

bool Dk1StreamDecoder::addReport(std::span<const std::uint8_t> bytes, double arrival, std::vector<Dk1Sample>& out) {
    const DecodeResult dec = decodeSensorReport(bytes);
    if (!dec.report) {
        ++counters_.rejected_reports;
        counters_.last_error = dec.error;
        return false;
    }
    const SensorReport& r = *dec.report;
    ++counters_.reports;
    const int n = r.sample_count;
    if (n == 0) return true;  // nothing sampled (e.g. a keep-alive echo right after boot)

    // Session-local tick of the oldest sample.
    std::int64_t oldest_local = 0;
    bool after_reset = false;
    bool reanchor = !have_session_;
    if (!have_session_) {
        oldest_local = r.timestamp_ms;
        ++counters_.sessions;
    } else {
        const double host_elapsed_ms = (arrival - last_arrival_s_) * 1000.0;
        const std::int64_t delta = unwrapDeltaMs(last_ts_, r.timestamp_ms, host_elapsed_ms);
        // The delta nearest the host's elapsed time may be negative (unwrapDeltaMs only offers forward ones).
        const bool steps_back = host_elapsed_ms >= 0.0 && delta < 65536 &&
                                std::abs(static_cast<double>(delta - 65536) - host_elapsed_ms) <
                                    std::abs(static_cast<double>(delta) - host_elapsed_ms);
        // The newest sample may not map to a host time (much) after the report arrived.
        const std::int64_t newest_ms_if_continuous = last_oldest_local_ms_ + delta + n - 1 + offset_ms_;
        const double lead_s = clock_.hostTime(static_cast<double>(newest_ms_if_continuous) * 1e-3) - arrival;
        const double tolerance_s = std::max(
            params_.max_timestamp_lead_s, params_.max_timestamp_lead_fraction * std::max(0.0, host_elapsed_ms) * 1e-3);
        if (steps_back || (std::isfinite(lead_s) && lead_s > tolerance_s)) {
            ++counters_.timestamp_discontinuities;
            reanchor = true;
            oldest_local = r.timestamp_ms;  // a fresh local timeline, placed below from the host clock
        } else {
            oldest_local = last_oldest_local_ms_ + delta;
            counters_.wraps += (oldest_local >> 16) - (last_oldest_local_ms_ >> 16);
            const std::int64_t lost_before = delta - last_count_;
            // 254 accumulated samples: the firmware zero-fills slot 0 and restarts the count; averages that follow
            // include the zero sample, so slot 0 of the first report after such a jump cannot be trusted.
            after_reset = lost_before >= 252;
        }
    }
    const bool first_of_session = reanchor;
    const std::int64_t newest_local = oldest_local + n - 1;

    if (reanchor) {
        // Place the session on the tracker timeline. The first session starts at the host clock's ms; a later one
        // continues the earlier timeline through the clock filter (host - device offset), floored to the 1 ms lattice;
        // so does a timestamp discontinuity, which keeps the filter's offset valid (host times stay right).
        const double o = ever_ ? clock_.offsetAt(lastTimeS()) : 0.0;
        const double newest_tracker_s = arrival - (std::isfinite(o) ? o : 0.0);
        offset_ms_ = static_cast<std::int64_t>(std::floor(newest_tracker_s * 1000.0 + 1e-6)) - newest_local;
        if (ever_ && oldest_local + offset_ms_ <= last_ms_) offset_ms_ = last_ms_ + 1 - oldest_local;
    }
    have_session_ = true;

    const std::int64_t newest_ms = newest_local + offset_ms_;
    clock_.addObservation(static_cast<double>(newest_ms) * 1e-3, arrival);

    const Eigen::Vector3d mag = params_.sensor_coordinates
                                    ? Eigen::Vector3d(r.mag_fields[0] * kCountsToSi, r.mag_fields[1] * kCountsToSi,
                                                      -r.mag_fields[2] * kCountsToSi)
                                    : r.mag();  // sensor mode: firmware sends (f0, f2, -f1); HMD mode: fields (x, z, y)
    const double temp_c = r.temperatureC();

    // Slots in time order. Every tick between the last delivered sample and the start of the next one is lost
    // (dropped reports, the firmware's reset, corrupt slots, a reconnect): one accounting for all of them.
    std::int64_t end_local = oldest_local - 1;
    for (int i = 0; i < r.validSlots(); ++i) {
        const int span = r.slotSpanMs(i);
        end_local += span;
        const std::int64_t t_ms = end_local + offset_ms_;
        Eigen::Vector3d accel = r.accel(i);
        Eigen::Vector3d gyro = r.gyro(i);
        if (params_.sensor_coordinates) {
            accel = fromSensorCoordinates(accel);
            gyro = fromSensorCoordinates(gyro);
        }
        // Slot 0 cannot be trusted after a reset, nor as the first average of a session (it may hold a reset's
        // zero sample from before the host listened).
        if (impossibleSlot(accel) || (i == 0 && (after_reset || (first_of_session && span > 1)))) {
            ++counters_.corrupt_slots;
            continue;
        }
        if (ever_ && t_ms <= last_ms_) {
            ++counters_.overlap_samples;
            continue;
        }
        // An averaged slot may reach back over ticks already delivered (a count the timestamps cannot hold, e.g.
        // 255 samples 1 ms after the last report): only the ticks after the last delivered one are new, so time
        // never goes back; the others are counted as overlap.
        const int new_span = ever_ ? static_cast<int>(std::min<std::int64_t>(span, t_ms - last_ms_)) : span;
        counters_.overlap_samples += span - new_span;
        Dk1Sample s;
        s.kind = span > 1 ? SampleKind::kAveraged : SampleKind::kMeasured;
        s.span_ms = new_span;
        s.mean_of_ms = span;
        s.session = session_;
        s.arrival_host_s = arrival;
        s.sample.t_s = static_cast<double>(t_ms) * 1e-3;
        s.sample.accel_imu = accel;
        s.sample.gyro_imu = gyro;
        s.sample.mag_imu = mag;
        s.sample.mag_valid = true;
        s.sample.temperature_c = temp_c;
        s.sample.host_t_s = clock_.hostTime(s.sample.t_s);
        const std::int64_t first_tick = t_ms - new_span + 1;
        if (ever_ && first_tick > last_ms_ + 1) emitGap(first_tick - last_ms_ - 1, s.sample, first_tick, arrival, out);
        if (span > 1 && params_.per_tick_samples) {
            for (int k = new_span - 1; k >= 0; --k) {
                Dk1Sample one = s;
                one.span_ms = 1;
                one.mean_end_ms = k;
                one.sample.t_s = static_cast<double>(t_ms - k) * 1e-3;
                one.sample.host_t_s = clock_.hostTime(one.sample.t_s);
                out.push_back(one);
                ++counters_.samples;
            }
        } else {
            out.push_back(s);
            ++counters_.samples;
        }
        counters_.measured_ticks += new_span;
        last_ms_ = t_ms;
        last_sample_ = s.sample;
        ever_ = true;
    }

    last_ts_ = r.timestamp_ms;
    last_count_ = n;
    last_oldest_local_ms_ = oldest_local;
    last_arrival_s_ = arrival;
    return true;
}

}  // namespace riftlab::tracker::dk1
