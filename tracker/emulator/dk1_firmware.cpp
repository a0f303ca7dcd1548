#include "tracker/emulator/dk1_firmware.hpp"

#include <algorithm>
#include <cmath>

#include "tracker/units.hpp"

namespace riftlab::tracker::emulator {

namespace {

template <std::size_t N>
std::uint16_t snapUp(std::uint16_t v, const std::array<std::uint16_t, N>& choices) {
    for (std::uint16_t c : choices)
        if (v <= c) return c;
    return choices.back();
}

// The firmware's accumulate_cast: round with the remainder carried to the next value of the same axis.
std::int32_t castWithCarry(double counts, double& remainder) {
    const double v = counts + remainder;
    const double r = std::round(v);
    remainder = v - r;
    return static_cast<std::int32_t>(std::llround(r));
}

}  // namespace

Dk1Firmware::Dk1Firmware(const FirmwareParams& params) : params_(params) { powerOn(); }

void Dk1Firmware::powerOn() {
    config_ = dk1::ConfigReport{};
    range_ = params_.boot_range;
    display_ = params_.display;
    keepalive_ms_ = 10000;
    last_set_command_.fill(0);
    last_command_id_ = 0;
    tick_counter_ = params_.boot_tick;
    ticks_since_command_ = 0;
    ticks_since_report_ = 0;
    streaming_ = true;
    mag_updates_ = -1;
    wire_ = dk1::SensorReport{};
    remainder_.fill(0.0);
    convert_remainder_.fill(0.0);
    clearPacket();
}

void Dk1Firmware::clearPacket() {
    count_ = 0;
    for (Slot& s : slots_) s = Slot{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0};
}

Dk1Firmware::Slot Dk1Firmware::readImu(const ImuSample& s) const {
    // The MPU-6000 saturates at its range; the firmware converts to SI before packing.
    const double a_max = range_.accel_range_g * kStandardGravity;
    const double g_max = range_.gyro_range_deg_s * kDegToRad;
    Slot out;
    out.accel = s.accel_imu.cwiseMax(-a_max).cwiseMin(a_max);
    out.gyro = s.gyro_imu.cwiseMax(-g_max).cwiseMin(g_max);
    out.temp_c = std::isfinite(s.temperature_c) ? s.temperature_c : params_.default_temperature_c;
    return out;
}

ConvertedSample Dk1Firmware::convert(const ImuSample& s, std::uint16_t timestamp_ms) {
    const Slot x = readImu(s);
    // With no sample pending the next report starts from the packing carries: take them over, so a tick sent alone
    // (1 kHz reports) gets exactly the packed counts.
    if (count_ == 0) convert_remainder_ = remainder_;
    ConvertedSample c;
    c.timestamp_ms = timestamp_ms;
    c.sample.t_s = s.t_s;
    for (int k = 0; k < 3; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        c.sample.accel_imu[k] = castWithCarry(x.accel[k] * 1e4, convert_remainder_[ku]) * 1e-4;
        c.sample.gyro_imu[k] = castWithCarry(x.gyro[k] * 1e4, convert_remainder_[3 + ku]) * 1e-4;
        // int16 register, wrapping like the packed field (never reached inside the 2.5 gauss range)
        const std::int32_t m =
            castWithCarry(mag_gauss_[k] * 1e4, convert_remainder_[static_cast<std::size_t>(6 + (k == 0 ? 0 : 3 - k))]);
        c.sample.mag_imu[k] = static_cast<std::int16_t>(static_cast<std::uint16_t>(m & 0xFFFF)) * 1e-4;
    }
    c.sample.temperature_c = static_cast<double>(static_cast<std::int16_t>(std::lround(x.temp_c * 100.0))) / 100.0;
    c.sample.mag_valid = true;
    return c;
}

std::optional<std::array<std::uint8_t, dk1::kSensorReportSize>> Dk1Firmware::tick(const ImuSample& sample,
                                                                                  bool endpoint_free) {
    ++counters_.ticks;
    const std::uint16_t now = tick_counter_++;
    ++ticks_since_command_;
    ++ticks_since_report_;

    // HMC5983 at 220 Hz: a new reading when the 220 Hz clock passes an edge, otherwise the last one repeats.
    const std::int64_t mag_edge = static_cast<std::int64_t>(std::floor(counters_.ticks * params_.mag_rate_hz / 1000.0));
    if (mag_edge != mag_updates_) {
        mag_updates_ = mag_edge;
        const double m_max = range_.mag_range_mgauss * 1e-3;
        mag_gauss_ = sample.mag_imu.cwiseMax(-m_max).cwiseMin(m_max);
    }

    if (params_.on_converted_sample) {
        ConvertedSample c = convert(sample, now);
        const bool keepalive_on = (config_.flags & dk1::config_flags::kCommandKeepAlive) != 0;
        c.streamed = streaming_ && !(keepalive_on && ticks_since_command_ > keepalive_ms_);
        params_.on_converted_sample(c);
    }

    const bool keepalive_on = (config_.flags & dk1::config_flags::kCommandKeepAlive) != 0;
    if (keepalive_on && ticks_since_command_ > keepalive_ms_) {
        if (streaming_) ++counters_.keepalive_stops;
        streaming_ = false;  // silently stop sending; resumes on the next SET_FEATURE
    }
    if (!streaming_) {
        ++counters_.discarded_ticks;
        clearPacket();
        return std::nullopt;
    }

    const Slot x = readImu(sample);
    if (count_ < 3) {
        if (count_ == 0) packet_ts_ = now;
        slots_[static_cast<std::size_t>(count_)] = x;
        ++count_;
    } else if (count_ < 254) {
        // Slot 0 becomes a running sum of the oldest samples; slots 1 and 2 keep the two newest.
        slots_[0].accel += slots_[1].accel;
        slots_[0].gyro += slots_[1].gyro;
        slots_[0].temp_c += slots_[1].temp_c;
        slots_[1] = slots_[2];
        slots_[2] = x;
        ++count_;
    } else {
        // The firmware's 254-sample reset: slot 0 zero-filled (not shifted), the incoming sample written to slot 2
        // (overwritten by the next one), count 2, timestamp moved to now - 2.
        ++counters_.resets_254;
        slots_[0] = Slot{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0};
        slots_[2] = x;
        count_ = 2;
        packet_ts_ = static_cast<std::uint16_t>(now - 2);
    }

    if (endpoint_free && count_ > 0 && ticks_since_report_ > config_.packet_interval) {
        ticks_since_report_ = 0;
        ++counters_.reports;
        auto bytes = buildReport();
        clearPacket();
        return bytes;
    }
    return std::nullopt;
}

std::array<std::uint8_t, dk1::kSensorReportSize> Dk1Firmware::buildReport() {
    wire_.sample_count = static_cast<std::uint8_t>(count_);
    wire_.timestamp_ms = packet_ts_;
    wire_.last_command_id = last_command_id_;
    const int valid = std::min(count_, 3);
    const double div0 = count_ > 3 ? static_cast<double>(count_ - 2) : 1.0;
    for (int i = 0; i < valid; ++i) {
        const Slot& s = slots_[static_cast<std::size_t>(i)];
        const double div = i == 0 ? div0 : 1.0;
        auto& w = wire_.slots[static_cast<std::size_t>(i)];
        for (int k = 0; k < 3; ++k) {
            w.accel[static_cast<std::size_t>(k)] =
                castWithCarry(s.accel[k] / div * 1e4, remainder_[static_cast<std::size_t>(k)]);
            w.gyro[static_cast<std::size_t>(k)] =
                castWithCarry(s.gyro[k] / div * 1e4, remainder_[static_cast<std::size_t>(3 + k)]);
        }
        if (i == 0) wire_.temperature_centi_c = static_cast<std::int16_t>(std::lround(s.temp_c / div * 100.0));
    }
    // Mag registers in the chip's X, Z, Y order; int16 cast without clamping (wraps).
    const double fields[3] = {mag_gauss_.x(), mag_gauss_.z(), mag_gauss_.y()};
    for (std::size_t k = 0; k < 3; ++k) {
        const std::int32_t c = castWithCarry(fields[k] * 1e4, remainder_[6 + k]);
        wire_.mag_fields[k] = static_cast<std::int16_t>(static_cast<std::uint16_t>(c & 0xFFFF));
    }
    return dk1::encodeSensorReport(wire_);
}

int Dk1Firmware::getFeature(std::span<std::uint8_t> buf) const {
    if (buf.empty()) return -1;
    const std::uint8_t id = buf[0];
    const std::uint16_t cmd = id < last_set_command_.size() ? last_set_command_[id] : 0;
    std::vector<std::uint8_t> b;
    switch (static_cast<dk1::FeatureId>(id)) {
        case dk1::FeatureId::kConfig: {
            auto c = config_;
            c.command_id = cmd;
            b = dk1::encodeConfig(c);
            break;
        }
        case dk1::FeatureId::kRange: {
            auto r = range_;
            r.command_id = cmd;
            b = dk1::encodeRange(r);
            break;
        }
        case dk1::FeatureId::kKeepAlive:
            b = dk1::encodeKeepAlive({cmd, keepalive_ms_});
            break;
        case dk1::FeatureId::kDisplayInfo: {
            auto d = display_;
            d.command_id = cmd;
            b = dk1::encodeDisplayInfo(d);
            break;
        }
        case dk1::FeatureId::kCalibrate: {
            auto c = params_.calibration;
            c.command_id = cmd;
            b = dk1::encodeCalibration(c);
            break;
        }
        case dk1::FeatureId::kSerial:
            b = dk1::encodeSerial({cmd, params_.serial});
            break;
        default:
            return -1;
    }
    const std::size_t n = std::min(buf.size(), b.size());
    std::copy_n(b.begin(), n, buf.begin());
    return static_cast<int>(n);
}

int Dk1Firmware::setFeature(std::span<const std::uint8_t> buf) {
    if (buf.size() < 3) return -1;
    const std::uint8_t id = buf[0];
    const auto fid = static_cast<dk1::FeatureId>(id);
    const std::size_t want = dk1::featureReportSize(fid);
    if (want == 0 || buf.size() < want) return -1;
    const std::uint16_t cmd = dk1::featureCommandId(buf);
    switch (fid) {
        case dk1::FeatureId::kConfig: {
            auto c = dk1::decodeConfig(buf);
            config_.flags = static_cast<std::uint8_t>(c->flags & 0x7F);  // bit 7 is not stored
            config_.packet_interval = c->packet_interval;                // sample rate is read-only (1000)
            break;
        }
        case dk1::FeatureId::kRange: {
            auto r = dk1::decodeRange(buf);
            range_.accel_range_g = static_cast<std::uint8_t>(snapUp<4>(r->accel_range_g, {2, 4, 8, 16}));
            range_.gyro_range_deg_s = snapUp<4>(r->gyro_range_deg_s, {250, 500, 1000, 2000});
            range_.mag_range_mgauss = snapUp<8>(r->mag_range_mgauss, {880, 1300, 1900, 2500, 4000, 4700, 5600, 8100});
            break;
        }
        case dk1::FeatureId::kKeepAlive:
            keepalive_ms_ = dk1::decodeKeepAlive(buf)->interval_ms;
            break;
        case dk1::FeatureId::kDisplayInfo:
            display_ = *dk1::decodeDisplayInfo(buf);
            break;
        case dk1::FeatureId::kSerial:
            ++counters_.serial_writes;
            params_.serial = dk1::decodeSerial(buf)->serial;
            break;
        case dk1::FeatureId::kDfu:
            ++counters_.dfu_requests;
            break;
        default:
            break;  // register and GPIO writes are accepted and ignored
    }
    if (id < last_set_command_.size()) last_set_command_[id] = cmd;
    last_command_id_ = cmd;
    ++counters_.set_reports;
    ticks_since_command_ = 0;  // any SET_FEATURE feeds the command keep-alive
    streaming_ = true;
    return static_cast<int>(want);
}

}  // namespace riftlab::tracker::emulator
