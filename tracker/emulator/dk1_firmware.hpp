// DK1 tracker firmware model: turns 1 kHz IMU samples (imu frame, SI, mag in gauss) into the exact input-report bytes
// the firmware sends, and answers the feature reports. Pure and deterministic: one call per 1 ms tick, the caller
// owns time and the USB side (tracker/hid/emulated_hid). Behaviour follows dk1-reference.md secs. 2-3 (docs/device.md
// lists what is modelled).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "tracker/dk1/dk1_protocol.hpp"
#include "tracker/imu_sample.hpp"

namespace riftlab::tracker::emulator {

// One IMU tick as the emulated sensor produced it, after the firmware's conversion to its fixed units and before
// packing: accel in 1e-4 m/s^2 steps and gyro in 1e-4 rad/s steps (range-clamped, rounded with the remainder carried
// per axis from tick to tick), mag in the int16 1e-4 gauss steps of the reading held at mag_rate_hz, temperature in
// the 0.01 deg C steps it reports. Values in SI (mag in gauss), t_s = the input sample's time. The carries are taken
// over from the packing state whenever no sample is pending, so a tick sent alone (1 kHz reports) gets exactly the
// packed counts; ticks accumulated into one report (slow host, 500 Hz) are converted one by one, while the report
// holds the mean in slot 0 and a single magnetometer reading.
struct ConvertedSample {
    ImuSample sample;                // accel/gyro/mag/temperature in the fixed steps above; mag_valid = true
    std::uint16_t timestamp_ms = 0;  // the 16-bit tick counter of this sample
    bool streamed = true;            // false when read while not streaming (the sample is discarded, never sent)
};

struct FirmwareParams {
    std::string serial = "RLEMU0000001";            // 12 characters, report 10
    std::uint16_t boot_tick = 0;                    // tick counter at power-on; near 65535 puts the first wrap early
    double default_temperature_c = 31.5;            // deg C when a sample has none
    double mag_rate_hz = 220.0;                     // HMC5983 output rate, Hz; readings repeat between updates
    dk1::RangeReport boot_range{0, 4, 1000, 1300};  // g, deg/s, mgauss at power-on (SDK raises mag to 2500)
    dk1::DisplayInfoReport display{};               // firmware defaults (type 1, 1280x800, 149760 x 93600 um, ...)
    // Factory calibration answered by report 3 (applied by the firmware before packing, so only reported): small
    // plausible offsets (counts of 1e-4 SI) and identity matrices, at 25 C.
    dk1::CalibrationReport calibration{0, {150, -80, 40}, {12, -7, 3}, {}, {}, 2500};
    // Optional test hook: called on every tick while powered (from the thread that calls tick()) with the converted
    // sample; empty = off. It observes only; packing and counters are the same with or without it.
    // A copy of the firmware (e.g. EmulatedBus::firmwareSnapshot()) copies the hook too.
    std::function<void(const ConvertedSample&)> on_converted_sample;
};

struct FirmwareCounters {
    std::int64_t ticks = 0;            // IMU samples read since power-on
    std::int64_t reports = 0;          // input reports built
    std::int64_t resets_254 = 0;       // times the 254-sample accumulation was dropped
    std::int64_t keepalive_stops = 0;  // times streaming stopped because no SET_FEATURE arrived in time
    std::int64_t discarded_ticks = 0;  // samples read while not streaming
    std::int64_t set_reports = 0;      // SET_FEATUREs accepted
    std::int64_t serial_writes = 0;    // SETs of report 10 (riftlab must never send one)
    std::int64_t dfu_requests = 0;     // SETs of report 6 (riftlab must never send one)
};

class Dk1Firmware {
public:
    explicit Dk1Firmware(const FirmwareParams& params = {});

    // Power-on or USB replug: all settings back to the boot defaults, counters kept.
    void powerOn();

    // One 1 kHz tick with this tick's IMU sample. endpoint_free: the host has taken the previous report (when it has
    // not, samples keep accumulating into the averaged slot). Returns the report when one is sent on this tick.
    std::optional<std::array<std::uint8_t, dk1::kSensorReportSize>> tick(const ImuSample& sample, bool endpoint_free);

    // GET_FEATURE: fills buf (buf[0] = report ID) and returns the length, or -1 for an unknown or unreadable ID.
    int getFeature(std::span<std::uint8_t> buf) const;
    // SET_FEATURE: returns the length accepted, or -1 when malformed. Any SET restarts the command keep-alive.
    int setFeature(std::span<const std::uint8_t> buf);

    bool streaming() const { return streaming_; }
    std::uint16_t tickCounter() const { return tick_counter_; }  // 16-bit timestamp of the next sample
    const dk1::ConfigReport& config() const { return config_; }
    const dk1::RangeReport& range() const { return range_; }
    std::uint16_t keepAliveMs() const { return keepalive_ms_; }
    const FirmwareCounters& counters() const { return counters_; }

private:
    struct Slot {
        Eigen::Vector3d accel, gyro;
        double temp_c;
    };
    void clearPacket();
    std::array<std::uint8_t, dk1::kSensorReportSize> buildReport();
    Slot readImu(const ImuSample& s) const;
    ConvertedSample convert(const ImuSample& s, std::uint16_t timestamp_ms);

    FirmwareParams params_;
    FirmwareCounters counters_;
    dk1::ConfigReport config_;
    dk1::RangeReport range_;
    dk1::DisplayInfoReport display_;
    std::uint16_t keepalive_ms_ = 10000;
    std::array<std::uint16_t, 11> last_set_command_{};  // per report ID, echoed by GETs
    std::uint16_t last_command_id_ = 0;

    std::uint16_t tick_counter_ = 0;
    std::int64_t ticks_since_command_ = 0;
    std::int64_t ticks_since_report_ = 0;
    bool streaming_ = true;

    // Packet being accumulated: slots 0..2, slot 0 a running sum once count > 3.
    int count_ = 0;
    std::uint16_t packet_ts_ = 0;
    std::array<Slot, 3> slots_{};
    Eigen::Vector3d mag_gauss_ = Eigen::Vector3d::Zero();
    std::int64_t mag_updates_ = -1;

    // Persistent report: unused slots keep the bytes of earlier reports; rounding remainders carry over.
    dk1::SensorReport wire_;
    std::array<double, 9> remainder_{};          // accel xyz, gyro xyz, mag fields 0..2
    std::array<double, 9> convert_remainder_{};  // the same carries, per tick, for on_converted_sample
};

}  // namespace riftlab::tracker::emulator
