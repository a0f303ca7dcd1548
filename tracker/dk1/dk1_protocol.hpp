// DK1 tracker USB HID protocol (docs/device.md, ../shared/docs/dk1-reference.md secs. 1-3): pure bytes <-> structs.
// Input report 1 (sensor samples) and feature reports 2, 3, 4, 8, 9, 10. All multi-byte fields little-endian; byte 0
// is the report ID, bytes 1-2 the command ID in every feature report. Units: raw counts are 1e-4 SI (m/s^2, rad/s,
// gauss); decoded values are SI. Frames: imu (HMD mode, frames.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace riftlab::tracker::dk1 {

// ---- USB identity -------------------------------------------------------------------------------------------------
inline constexpr std::uint16_t kVendorId = 0x2833;               // Oculus VR
inline constexpr std::uint16_t kProductId = 0x0001;              // DK1 tracker
inline constexpr const char* kManufacturer = "Oculus VR, Inc.";  // also required: VR-Tek and others reuse 2833:0001

// ---- Report IDs and lengths (lengths include the report-ID byte) --------------------------------------------------
inline constexpr std::uint8_t kSensorReportId = 1;
inline constexpr std::size_t kSensorReportSize = 62;     // firmware DATA_PACKET_SIZE
inline constexpr std::size_t kSensorReportMaxSize = 64;  // some stacks pad to the endpoint size
enum class FeatureId : std::uint8_t {
    kConfig = 2,
    kCalibrate = 3,
    kRange = 4,
    kRegister = 5,
    kDfu = 6,  // never sent by riftlab: reboots into the bootloader
    kGpio = 7,
    kKeepAlive = 8,
    kDisplayInfo = 9,
    kSerial = 10,  // read-only for riftlab: writing it replaces the serial for good
};
inline constexpr std::size_t kConfigSize = 7;
inline constexpr std::size_t kCalibrateSize = 69;
inline constexpr std::size_t kRangeSize = 8;
inline constexpr std::size_t kKeepAliveSize = 5;
inline constexpr std::size_t kDisplayInfoSize = 56;
inline constexpr std::size_t kSerialSize = 15;
std::size_t featureReportSize(FeatureId id);  // 0 for IDs riftlab does not handle

inline constexpr double kCountsToSi = 1e-4;            // accel m/s^2, gyro rad/s, mag gauss, per count
inline constexpr std::int32_t kMax21 = (1 << 20) - 1;  // +1,048,575
inline constexpr std::int32_t kMin21 = -(1 << 20);     // -1,048,576

// ---- 21-bit packing -------------------------------------------------------------------------------------------------
// Three signed 21-bit values in 8 bytes, big-endian in the bit stream: x = b0 b1 b2[7:3], y = b2[2:0] b3 b4 b5[7:6],
// z = b5[5:0] b6 b7[7:1]; bit 0 of b7 unused. Values outside the 21-bit range wrap (as the firmware's bitfield does).
std::array<std::int32_t, 3> unpack21(std::span<const std::uint8_t, 8> in);
void pack21(const std::array<std::int32_t, 3>& v, std::span<std::uint8_t, 8> out);

// ---- Input report 1 -------------------------------------------------------------------------------------------------
struct RawSensorSlot {
    std::array<std::int32_t, 3> accel{};  // counts, 1e-4 m/s^2
    std::array<std::int32_t, 3> gyro{};   // counts, 1e-4 rad/s
};

struct SensorReport {
    std::uint8_t sample_count = 0;         // samples accumulated since the last report (may exceed 3; see valid_slots)
    std::uint16_t timestamp_ms = 0;        // 1 kHz tick of the oldest sample, wraps at 65536
    std::uint16_t last_command_id = 0;     // command ID of the last SET_FEATURE the tracker received
    std::int16_t temperature_centi_c = 0;  // 0.01 deg C, from slot 0
    std::array<RawSensorSlot, 3> slots{};  // only valid_slots are meaningful; the rest hold stale bytes
    std::array<std::int16_t, 3> mag_fields{};  // raw field order as sent: (x, z, y) of the HMC5983, 1e-4 gauss

    int validSlots() const { return sample_count < 3 ? sample_count : 3; }
    // Ticks covered by slot i: slot 0 covers sample_count - 2 ticks when sample_count > 3 (an average), else 1.
    int slotSpanMs(int i) const { return (i == 0 && sample_count > 3) ? sample_count - 2 : 1; }
    Eigen::Vector3d accel(int i) const;  // m/s^2, imu frame
    Eigen::Vector3d gyro(int i) const;   // rad/s, imu frame
    Eigen::Vector3d mag() const;         // gauss, imu frame: (field0, field2, field1), the DK1 field order swap
    double temperatureC() const { return temperature_centi_c * 0.01; }
};

enum class DecodeError {
    kEmpty,     // zero bytes
    kWrongId,   // byte 0 is not report 1
    kTooShort,  // fewer than 62 bytes
    kTooLong,   // more than 64 bytes
};
const char* describe(DecodeError e);

struct DecodeResult {
    std::optional<SensorReport> report;
    DecodeError error = DecodeError::kEmpty;  // meaningful when !report
};

// Decodes input report 1 (62 bytes; 64 accepted). Short, oversize and foreign reports are rejected with a reason.
DecodeResult decodeSensorReport(std::span<const std::uint8_t> bytes);
// Encodes exactly as the firmware does (62 bytes). Slots beyond validSlots() are written as given (stale bytes).
std::array<std::uint8_t, kSensorReportSize> encodeSensorReport(const SensorReport& r);

// ---- Feature reports ------------------------------------------------------------------------------------------------
namespace config_flags {
inline constexpr std::uint8_t kRawMode = 0x01;
inline constexpr std::uint8_t kCalibrationTest = 0x02;
inline constexpr std::uint8_t kUseCalibration = 0x04;
inline constexpr std::uint8_t kAutoCalibration = 0x08;
inline constexpr std::uint8_t kMotionKeepAlive = 0x10;
inline constexpr std::uint8_t kCommandKeepAlive = 0x20;
inline constexpr std::uint8_t kSensorCoordinates = 0x40;  // cleared = HMD mode (riftlab's imu frame)
}  // namespace config_flags

struct ConfigReport {  // report 2
    std::uint16_t command_id = 0;
    std::uint8_t flags = config_flags::kUseCalibration | config_flags::kAutoCalibration |
                         config_flags::kCommandKeepAlive;  // firmware boot default
    std::uint8_t packet_interval = 1;                      // ticks; rate = 1000 / (interval + 1) Hz
    std::uint16_t sample_rate_hz = 1000;                   // read-only, fixed by the firmware
    double reportRateHz() const { return 1000.0 / (packet_interval + 1.0); }
};

struct RangeReport {  // report 4
    std::uint16_t command_id = 0;
    std::uint8_t accel_range_g = 4;         // 2/4/8/16 g
    std::uint16_t gyro_range_deg_s = 1000;  // 250/500/1000/2000 deg/s
    std::uint16_t mag_range_mgauss = 1300;  // 880...8100 milligauss
};

struct KeepAliveReport {  // report 8
    std::uint16_t command_id = 0;
    std::uint16_t interval_ms = 10000;
};

struct DisplayInfoReport {  // report 9
    std::uint16_t command_id = 0;
    std::uint8_t distortion_type = 1;  // low nibble: 0 none, 1 screen only, 2 with distortion K
    std::uint16_t h_resolution = 1280;
    std::uint16_t v_resolution = 800;
    std::uint32_t h_screen_size_um = 149760;
    std::uint32_t v_screen_size_um = 93600;
    std::uint32_t v_center_um = 46800;
    std::uint32_t lens_separation_um = 63500;
    std::uint32_t eye_to_screen_left_um = 49800;
    std::uint32_t eye_to_screen_right_um = 49800;
    std::array<float, 6> distortion_k{};  // little-endian IEEE float32
};

struct CalibrationReport {  // report 3 (read-only): factory IMU calibration, already applied by the firmware
    std::uint16_t command_id = 0;
    std::array<std::int32_t, 3> accel_offset{};                 // counts, 1e-4 m/s^2
    std::array<std::int32_t, 3> gyro_offset{};                  // counts, 1e-4 rad/s
    std::array<std::array<std::int32_t, 3>, 3> accel_matrix{};  // diag (scale - 1)(2^20 - 1), off-diag value (2^20 - 1)
    std::array<std::array<std::int32_t, 3>, 3> gyro_matrix{};
    std::int16_t temperature_centi_c = 0;
    Eigen::Matrix3d accelScale() const;  // decoded 3x3 scale / cross-axis matrix
    Eigen::Matrix3d gyroScale() const;
};

struct SerialReport {  // report 10 (read-only)
    std::uint16_t command_id = 0;
    std::string serial;  // up to 12 characters
};

// Encoders give the exact bytes for hid_send_feature_report / a firmware's GET answer; decoders check ID and length.
std::vector<std::uint8_t> encodeConfig(const ConfigReport& r);
std::vector<std::uint8_t> encodeRange(const RangeReport& r);
std::vector<std::uint8_t> encodeKeepAlive(const KeepAliveReport& r);
std::vector<std::uint8_t> encodeDisplayInfo(const DisplayInfoReport& r);
std::vector<std::uint8_t> encodeCalibration(const CalibrationReport& r);
std::vector<std::uint8_t> encodeSerial(const SerialReport& r);
Expected<ConfigReport> decodeConfig(std::span<const std::uint8_t> b);
Expected<RangeReport> decodeRange(std::span<const std::uint8_t> b);
Expected<KeepAliveReport> decodeKeepAlive(std::span<const std::uint8_t> b);
Expected<DisplayInfoReport> decodeDisplayInfo(std::span<const std::uint8_t> b);
Expected<CalibrationReport> decodeCalibration(std::span<const std::uint8_t> b);
Expected<SerialReport> decodeSerial(std::span<const std::uint8_t> b);

// Reads the command ID (bytes 1-2) of any feature report; 0 when too short.
std::uint16_t featureCommandId(std::span<const std::uint8_t> b);

// Optics derived from the display info the way SDK 0.2.x does it (type 1 reports keep the SDK's DK1 constants).
struct DerivedOptics {
    double h_screen_size_m = 0.14976;
    double v_screen_size_m = 0.0936;
    double v_center_m = 0.0468;
    double lens_separation_m = 0.0635;
    double eye_to_screen_m = 0.041;  // SDK's 7-inch DK1 value when distortion_type is 1
    std::array<double, 4> distortion_k{1.0, 0.22, 0.24, 0.0};
    double lens_center_offset = 0.15198;  // 4 (h/4 - lens_sep/2) / h, in per-eye normalized units
    double distortion_scale = 1.7146;     // S = f(r_fit)/r_fit at the fit point (-1, 0); render target enlarged by S
    double fov_y_deg = 125.9;             // deg, 2 atan(v_screen / 2 * S / eye_to_screen)
    bool uses_report_distortion = false;  // true when distortion_type & 0x0F == 2 (K and eye distance taken)
};
DerivedOptics deriveOptics(const DisplayInfoReport& d);

}  // namespace riftlab::tracker::dk1
