#include "tracker/dk1/dk1_protocol.hpp"

#include <cmath>
#include <cstring>

#include "tracker/units.hpp"

namespace riftlab::tracker::dk1 {

namespace {

std::uint16_t le16(std::span<const std::uint8_t> b, std::size_t at) {
    return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}
std::uint32_t le32(std::span<const std::uint8_t> b, std::size_t at) {
    return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8) |
           (static_cast<std::uint32_t>(b[at + 2]) << 16) | (static_cast<std::uint32_t>(b[at + 3]) << 24);
}
void put16(std::vector<std::uint8_t>& b, std::size_t at, std::uint16_t v) {
    b[at] = static_cast<std::uint8_t>(v & 0xFF);
    b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF);
}

std::vector<std::uint8_t> featureBuffer(FeatureId id, std::uint16_t command_id) {
    std::vector<std::uint8_t> b(featureReportSize(id), 0);
    b[0] = static_cast<std::uint8_t>(id);
    put16(b, 1, command_id);
    return b;
}

// Checks the ID byte and the exact length of a feature report; the error names the report.
Expected<void> checkFeature(std::span<const std::uint8_t> b, FeatureId id, const char* name) {
    const std::size_t want = featureReportSize(id);
    if (b.empty() || b[0] != static_cast<std::uint8_t>(id)) {
        return makeError(ErrorCode::kParse, std::string("DK1 ") + name + " report: wrong report ID " +
                                                (b.empty() ? std::string("(empty)") : std::to_string(b[0])) +
                                                ", expected " + std::to_string(static_cast<int>(id)));
    }
    if (b.size() < want) {
        return makeError(ErrorCode::kParse, std::string("DK1 ") + name + " report: " + std::to_string(b.size()) +
                                                " bytes, expected " + std::to_string(want));
    }
    return {};
}

std::array<std::int32_t, 3> packedAt(std::span<const std::uint8_t> b, std::size_t at) {
    return unpack21(std::span<const std::uint8_t, 8>(b.data() + at, 8));
}
void packAt(std::vector<std::uint8_t>& b, std::size_t at, const std::array<std::int32_t, 3>& v) {
    pack21(v, std::span<std::uint8_t, 8>(b.data() + at, 8));
}

Eigen::Matrix3d scaleMatrix(const std::array<std::array<std::int32_t, 3>, 3>& m) {
    constexpr double kUnit = (1 << 20) - 1;
    Eigen::Matrix3d out;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            const double v = m[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] / kUnit;
            out(r, c) = r == c ? 1.0 + v : v;
        }
    }
    return out;
}

}  // namespace

std::size_t featureReportSize(FeatureId id) {
    switch (id) {
        case FeatureId::kConfig:
            return kConfigSize;
        case FeatureId::kCalibrate:
            return kCalibrateSize;
        case FeatureId::kRange:
            return kRangeSize;
        case FeatureId::kRegister:
            return 6;
        case FeatureId::kDfu:
            return 4;
        case FeatureId::kGpio:
            return 5;
        case FeatureId::kKeepAlive:
            return kKeepAliveSize;
        case FeatureId::kDisplayInfo:
            return kDisplayInfoSize;
        case FeatureId::kSerial:
            return kSerialSize;
    }
    return 0;
}

std::array<std::int32_t, 3> unpack21(std::span<const std::uint8_t, 8> b) {
    // Assemble each value into the top 21 bits of a 32-bit word, then shift right arithmetically by 11: that
    // sign-extends from bit 20 (the firmware uses a signed 21-bit bitfield).
    auto sext = [](std::uint32_t top21) { return static_cast<std::int32_t>(top21) >> 11; };
    const std::uint32_t x = (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8);
    const std::uint32_t y = (std::uint32_t{b[2]} << 29) | (std::uint32_t{b[3]} << 21) | (std::uint32_t{b[4]} << 13) |
                            (std::uint32_t{b[5]} << 5);
    const std::uint32_t z = (std::uint32_t{b[5]} << 26) | (std::uint32_t{b[6]} << 18) | (std::uint32_t{b[7]} << 10);
    return {sext(x & 0xFFFFF800u), sext(y & 0xFFFFF800u), sext(z & 0xFFFFF800u)};
}

void pack21(const std::array<std::int32_t, 3>& v, std::span<std::uint8_t, 8> b) {
    // 63-bit big-endian stream x(21) y(21) z(21) then one unused zero bit.
    const std::uint64_t x = static_cast<std::uint32_t>(v[0]) & 0x1FFFFFu;
    const std::uint64_t y = static_cast<std::uint32_t>(v[1]) & 0x1FFFFFu;
    const std::uint64_t z = static_cast<std::uint32_t>(v[2]) & 0x1FFFFFu;
    const std::uint64_t bits = (x << 43) | (y << 22) | (z << 1);
    for (int i = 0; i < 8; ++i) b[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(bits >> (56 - 8 * i));
}

Eigen::Vector3d SensorReport::accel(int i) const {
    const auto& a = slots[static_cast<std::size_t>(i)].accel;
    return Eigen::Vector3d(a[0], a[1], a[2]) * kCountsToSi;
}
Eigen::Vector3d SensorReport::gyro(int i) const {
    const auto& g = slots[static_cast<std::size_t>(i)].gyro;
    return Eigen::Vector3d(g[0], g[1], g[2]) * kCountsToSi;
}
Eigen::Vector3d SensorReport::mag() const {
    // The HMC5983 registers come out as X, Z, Y and the firmware copies them in that order.
    return Eigen::Vector3d(mag_fields[0], mag_fields[2], mag_fields[1]) * kCountsToSi;
}

const char* describe(DecodeError e) {
    switch (e) {
        case DecodeError::kEmpty:
            return "empty report";
        case DecodeError::kWrongId:
            return "not a sensor report (report ID is not 1)";
        case DecodeError::kTooShort:
            return "sensor report shorter than 62 bytes";
        case DecodeError::kTooLong:
            return "sensor report longer than 64 bytes";
    }
    return "unknown";
}

DecodeResult decodeSensorReport(std::span<const std::uint8_t> b) {
    DecodeResult out;
    if (b.empty()) {
        out.error = DecodeError::kEmpty;
        return out;
    }
    if (b[0] != kSensorReportId) {
        out.error = DecodeError::kWrongId;
        return out;
    }
    if (b.size() < kSensorReportSize) {
        out.error = DecodeError::kTooShort;
        return out;
    }
    if (b.size() > kSensorReportMaxSize) {
        out.error = DecodeError::kTooLong;
        return out;
    }
    SensorReport r;
    r.sample_count = b[1];
    r.timestamp_ms = le16(b, 2);
    r.last_command_id = le16(b, 4);
    r.temperature_centi_c = static_cast<std::int16_t>(le16(b, 6));
    for (std::size_t i = 0; i < 3; ++i) {
        r.slots[i].accel = packedAt(b, 8 + 16 * i);
        r.slots[i].gyro = packedAt(b, 16 + 16 * i);
    }
    for (std::size_t i = 0; i < 3; ++i) r.mag_fields[i] = static_cast<std::int16_t>(le16(b, 56 + 2 * i));
    out.report = r;
    return out;
}

std::array<std::uint8_t, kSensorReportSize> encodeSensorReport(const SensorReport& r) {
    std::vector<std::uint8_t> b(kSensorReportSize, 0);
    b[0] = kSensorReportId;
    b[1] = r.sample_count;
    put16(b, 2, r.timestamp_ms);
    put16(b, 4, r.last_command_id);
    put16(b, 6, static_cast<std::uint16_t>(r.temperature_centi_c));
    for (std::size_t i = 0; i < 3; ++i) {
        packAt(b, 8 + 16 * i, r.slots[i].accel);
        packAt(b, 16 + 16 * i, r.slots[i].gyro);
    }
    for (std::size_t i = 0; i < 3; ++i) put16(b, 56 + 2 * i, static_cast<std::uint16_t>(r.mag_fields[i]));
    std::array<std::uint8_t, kSensorReportSize> out{};
    std::memcpy(out.data(), b.data(), out.size());
    return out;
}

std::uint16_t featureCommandId(std::span<const std::uint8_t> b) { return b.size() < 3 ? 0 : le16(b, 1); }

std::vector<std::uint8_t> encodeConfig(const ConfigReport& r) {
    auto b = featureBuffer(FeatureId::kConfig, r.command_id);
    b[3] = r.flags;
    b[4] = r.packet_interval;
    put16(b, 5, r.sample_rate_hz);
    return b;
}
Expected<ConfigReport> decodeConfig(std::span<const std::uint8_t> b) {
    if (auto ok = checkFeature(b, FeatureId::kConfig, "config"); !ok) return ok.error();
    ConfigReport r;
    r.command_id = le16(b, 1);
    r.flags = b[3];
    r.packet_interval = b[4];
    r.sample_rate_hz = le16(b, 5);
    return r;
}

std::vector<std::uint8_t> encodeRange(const RangeReport& r) {
    auto b = featureBuffer(FeatureId::kRange, r.command_id);
    b[3] = r.accel_range_g;
    put16(b, 4, r.gyro_range_deg_s);
    put16(b, 6, r.mag_range_mgauss);
    return b;
}
Expected<RangeReport> decodeRange(std::span<const std::uint8_t> b) {
    if (auto ok = checkFeature(b, FeatureId::kRange, "range"); !ok) return ok.error();
    RangeReport r;
    r.command_id = le16(b, 1);
    r.accel_range_g = b[3];
    r.gyro_range_deg_s = le16(b, 4);
    r.mag_range_mgauss = le16(b, 6);
    return r;
}

std::vector<std::uint8_t> encodeKeepAlive(const KeepAliveReport& r) {
    auto b = featureBuffer(FeatureId::kKeepAlive, r.command_id);
    put16(b, 3, r.interval_ms);
    return b;
}
Expected<KeepAliveReport> decodeKeepAlive(std::span<const std::uint8_t> b) {
    if (auto ok = checkFeature(b, FeatureId::kKeepAlive, "keep-alive"); !ok) return ok.error();
    return KeepAliveReport{le16(b, 1), le16(b, 3)};
}

std::vector<std::uint8_t> encodeDisplayInfo(const DisplayInfoReport& r) {
    auto b = featureBuffer(FeatureId::kDisplayInfo, r.command_id);
    b[3] = r.distortion_type;
    put16(b, 4, r.h_resolution);
    put16(b, 6, r.v_resolution);
    put32(b, 8, r.h_screen_size_um);
    put32(b, 12, r.v_screen_size_um);
    put32(b, 16, r.v_center_um);
    put32(b, 20, r.lens_separation_um);
    put32(b, 24, r.eye_to_screen_left_um);
    put32(b, 28, r.eye_to_screen_right_um);
    for (std::size_t i = 0; i < 6; ++i) {
        std::uint32_t bits = 0;
        std::memcpy(&bits, &r.distortion_k[i], 4);
        put32(b, 32 + 4 * i, bits);
    }
    return b;
}
Expected<DisplayInfoReport> decodeDisplayInfo(std::span<const std::uint8_t> b) {
    if (auto ok = checkFeature(b, FeatureId::kDisplayInfo, "display info"); !ok) return ok.error();
    DisplayInfoReport r;
    r.command_id = le16(b, 1);
    r.distortion_type = b[3];
    r.h_resolution = le16(b, 4);
    r.v_resolution = le16(b, 6);
    r.h_screen_size_um = le32(b, 8);
    r.v_screen_size_um = le32(b, 12);
    r.v_center_um = le32(b, 16);
    r.lens_separation_um = le32(b, 20);
    r.eye_to_screen_left_um = le32(b, 24);
    r.eye_to_screen_right_um = le32(b, 28);
    for (std::size_t i = 0; i < 6; ++i) {
        const std::uint32_t bits = le32(b, 32 + 4 * i);  // all four bytes (OpenHMD's READFLOAT reads only one)
        std::memcpy(&r.distortion_k[i], &bits, 4);
    }
    return r;
}

std::vector<std::uint8_t> encodeCalibration(const CalibrationReport& r) {
    auto b = featureBuffer(FeatureId::kCalibrate, r.command_id);
    packAt(b, 3, r.accel_offset);
    packAt(b, 11, r.gyro_offset);
    for (std::size_t i = 0; i < 3; ++i) packAt(b, 19 + 8 * i, r.accel_matrix[i]);
    for (std::size_t i = 0; i < 3; ++i) packAt(b, 43 + 8 * i, r.gyro_matrix[i]);
    put16(b, 67, static_cast<std::uint16_t>(r.temperature_centi_c));
    return b;
}
Expected<CalibrationReport> decodeCalibration(std::span<const std::uint8_t> b) {
    if (auto ok = checkFeature(b, FeatureId::kCalibrate, "calibration"); !ok) return ok.error();
    CalibrationReport r;
    r.command_id = le16(b, 1);
    r.accel_offset = packedAt(b, 3);
    r.gyro_offset = packedAt(b, 11);
    for (std::size_t i = 0; i < 3; ++i) r.accel_matrix[i] = packedAt(b, 19 + 8 * i);
    for (std::size_t i = 0; i < 3; ++i) r.gyro_matrix[i] = packedAt(b, 43 + 8 * i);
    r.temperature_centi_c = static_cast<std::int16_t>(le16(b, 67));
    return r;
}
Eigen::Matrix3d CalibrationReport::accelScale() const { return scaleMatrix(accel_matrix); }
Eigen::Matrix3d CalibrationReport::gyroScale() const { return scaleMatrix(gyro_matrix); }

std::vector<std::uint8_t> encodeSerial(const SerialReport& r) {
    auto b = featureBuffer(FeatureId::kSerial, r.command_id);
    for (std::size_t i = 0; i < 12 && i < r.serial.size(); ++i) b[3 + i] = static_cast<std::uint8_t>(r.serial[i]);
    return b;
}
Expected<SerialReport> decodeSerial(std::span<const std::uint8_t> b) {
    if (auto ok = checkFeature(b, FeatureId::kSerial, "serial"); !ok) return ok.error();
    SerialReport r;
    r.command_id = le16(b, 1);
    for (std::size_t i = 3; i < 15 && b[i] != 0; ++i) {
        const char c = static_cast<char>(b[i]);
        r.serial.push_back(c >= 0x20 && c < 0x7F ? c : '?');  // printable only: this string is shown to the user
    }
    return r;
}

DerivedOptics deriveOptics(const DisplayInfoReport& d) {
    DerivedOptics o;
    o.h_screen_size_m = d.h_screen_size_um * 1e-6;
    o.v_screen_size_m = d.v_screen_size_um * 1e-6;
    o.v_center_m = d.v_center_um * 1e-6;
    o.lens_separation_m = d.lens_separation_um * 1e-6;
    o.uses_report_distortion = (d.distortion_type & 0x0F) == 2;
    // K floats that are NaN or infinite (a corrupt report) describe no lens: keep the SDK's DK1 constants instead.
    for (std::size_t i = 0; i < 4; ++i) {
        o.uses_report_distortion = o.uses_report_distortion && std::isfinite(d.distortion_k[i]);
    }
    if (o.uses_report_distortion) {
        o.eye_to_screen_m = 0.5 * (d.eye_to_screen_left_um + d.eye_to_screen_right_um) * 1e-6;
        for (std::size_t i = 0; i < 4; ++i) o.distortion_k[i] = d.distortion_k[i];
    } else {
        // SDK 0.2.x ignores the report's eye distance and K for type 1 and uses its DK1 constants (7-inch panel).
        o.eye_to_screen_m = o.h_screen_size_m > 0.14 ? 0.041 : 0.0387;
        o.distortion_k = o.h_screen_size_m > 0.14 ? std::array<double, 4>{1.0, 0.22, 0.24, 0.0}
                                                  : std::array<double, 4>{1.0, 0.18, 0.115, 0.0};
    }
    if (o.h_screen_size_m > 0.0) {
        o.lens_center_offset = 4.0 * (o.h_screen_size_m / 4.0 - o.lens_separation_m / 2.0) / o.h_screen_size_m;
    }
    // Fit point (-1, 0): r = 1 + offset; distortion scale S = f(r)/r; FOV = 2 atan(v/2 * S / eye_to_screen).
    const double r = 1.0 + o.lens_center_offset;
    const double r2 = r * r;
    const auto& k = o.distortion_k;
    const double scale = k[0] + k[1] * r2 + k[2] * r2 * r2 + k[3] * r2 * r2 * r2;
    if (o.eye_to_screen_m > 0.0) {
        o.fov_y_deg = 2.0 * std::atan(o.v_screen_size_m / 2.0 * scale / o.eye_to_screen_m) * kRadToDeg;
    }
    o.distortion_scale = scale;
    return o;
}

}  // namespace riftlab::tracker::dk1
