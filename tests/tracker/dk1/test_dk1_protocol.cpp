// DK1 report decoding and encoding against hand-built byte arrays (dk1-reference.md secs. 2-3).
#include <catch2/catch.hpp>
#include <vector>

#include "tracker/dk1/dk1_protocol.hpp"

using namespace riftlab::tracker::dk1;

namespace {

// A 62-byte report 1 with the header filled in and all samples zero.
std::vector<std::uint8_t> header(std::uint8_t count, std::uint16_t ts, std::uint16_t cmd = 0, std::int16_t temp = 0) {
    std::vector<std::uint8_t> b(62, 0);
    b[0] = 1;
    b[1] = count;
    b[2] = static_cast<std::uint8_t>(ts & 0xFF);
    b[3] = static_cast<std::uint8_t>(ts >> 8);
    b[4] = static_cast<std::uint8_t>(cmd & 0xFF);
    b[5] = static_cast<std::uint8_t>(cmd >> 8);
    b[6] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(temp) & 0xFF);
    b[7] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(temp) >> 8);
    return b;
}

}  // namespace

TEST_CASE("21-bit values sign-extend at the limits of the range", "[device][decode]") {
    // x = +1048575 (0 then twenty 1s), y = -1 (twenty-one 1s), z = -1048576 (1 then twenty 0s), written bit by bit:
    // b0 b1 b2[7:3] = x; b2[2:0] b3 b4 b5[7:6] = y; b5[5:0] b6 b7[7:1] = z.
    const std::uint8_t block[8] = {0x7F, 0xFF, 0xFF, 0xFF, 0xFF, 0xE0, 0x00, 0x00};
    auto v = unpack21(std::span<const std::uint8_t, 8>(block, 8));
    CHECK(v[0] == 1048575);
    CHECK(v[1] == -1);
    CHECK(v[2] == -1048576);

    // x = -1048576, y = +1048575, z = +1048575.
    const std::uint8_t block2[8] = {0x80, 0x00, 0x03, 0xFF, 0xFF, 0xDF, 0xFF, 0xFE};
    v = unpack21(std::span<const std::uint8_t, 8>(block2, 8));
    CHECK(v[0] == -1048576);
    CHECK(v[1] == 1048575);
    CHECK(v[2] == 1048575);

    // The unused last bit does not leak into z.
    const std::uint8_t block3[8] = {0, 0, 0, 0, 0, 0, 0, 0x01};
    CHECK(unpack21(std::span<const std::uint8_t, 8>(block3, 8))[2] == 0);

    // pack21 writes the same bytes, and wraps values beyond 21 bits like the firmware's bitfield.
    std::uint8_t out[8];
    pack21({-1048576, 1048575, 1048575}, std::span<std::uint8_t, 8>(out, 8));
    CHECK(std::vector<std::uint8_t>(out, out + 8) == std::vector<std::uint8_t>(block2, block2 + 8));
    pack21({1048576, 0, 0}, std::span<std::uint8_t, 8>(out, 8));  // +2^20 wraps to -2^20
    CHECK(unpack21(std::span<const std::uint8_t, 8>(out, 8))[0] == -1048576);
}

TEST_CASE("a sensor report decodes header, scaled samples and the swapped magnetometer", "[device][decode]") {
    auto b = header(2, 0xBEEF, 0x0102, 3150);
    // slot 0 accel x = +98067 counts (9.8067 m/s^2): 98067 = 0x17F13 -> 21 bits 0 0001 0111 1111 0001 0011.
    // x occupies b0 b1 b2[7:3]: value << 3 over 24 bits = 0x0BF898.
    b[8] = 0x0B;
    b[9] = 0xF8;
    b[10] = 0x98;
    // slot 1 gyro z = -10000 counts (-1 rad/s): -10000 & 0x1FFFFF = 0x1FD8F0; z sits at bits b5[5:0] b6 b7[7:1].
    const std::uint32_t z = 0x1FD8F0u;
    b[24 + 8 + 5] = static_cast<std::uint8_t>(z >> 15);          // top 6 bits of z
    b[24 + 8 + 6] = static_cast<std::uint8_t>((z >> 7) & 0xFF);  // next 8
    b[24 + 8 + 7] = static_cast<std::uint8_t>((z & 0x7F) << 1);  // last 7, bit 0 unused
    // mag fields in the order the HMC5983 sends them: X, Z, Y.
    b[56] = 100;
    b[57] = 0;  // field 0 = 100   -> x = 0.0100 gauss
    b[58] = 0x38;
    b[59] = 0xFF;  // field 1 = -200  -> z = -0.0200 gauss
    b[60] = 0x2C;
    b[61] = 0x01;  // field 2 = 300   -> y = 0.0300 gauss

    const DecodeResult d = decodeSensorReport(b);
    REQUIRE(d.report);
    const SensorReport& r = *d.report;
    CHECK(r.sample_count == 2);
    CHECK(r.timestamp_ms == 0xBEEF);
    CHECK(r.last_command_id == 0x0102);
    CHECK(r.temperatureC() == Approx(31.50));
    CHECK(r.validSlots() == 2);
    CHECK(r.accel(0).x() == Approx(9.8067));
    CHECK(r.accel(0).y() == 0.0);
    CHECK(r.gyro(1).z() == Approx(-1.0));
    CHECK(r.mag().x() == Approx(0.0100));
    CHECK(r.mag().y() == Approx(0.0300));   // field 2
    CHECK(r.mag().z() == Approx(-0.0200));  // field 1
}

TEST_CASE("count above 3: only three slots are valid and slot 0 spans count - 2 ticks", "[device][decode]") {
    auto b = header(7, 1000);
    const DecodeResult d = decodeSensorReport(b);
    REQUIRE(d.report);
    CHECK(d.report->validSlots() == 3);
    CHECK(d.report->slotSpanMs(0) == 5);
    CHECK(d.report->slotSpanMs(1) == 1);
    CHECK(d.report->slotSpanMs(2) == 1);
    auto one = decodeSensorReport(header(1, 1000));
    REQUIRE(one.report);
    CHECK(one.report->validSlots() == 1);
    CHECK(one.report->slotSpanMs(0) == 1);
}

TEST_CASE("short, oversize and foreign reports are rejected with a reason", "[device][decode]") {
    auto b = header(1, 0);
    CHECK(decodeSensorReport(std::span<const std::uint8_t>(b.data(), 61)).error == DecodeError::kTooShort);
    std::vector<std::uint8_t> b64 = b;
    b64.resize(64, 0xAA);
    CHECK(decodeSensorReport(b64).report.has_value());  // 64 accepted (padded by some stacks)
    std::vector<std::uint8_t> b65 = b;
    b65.resize(65, 0);
    CHECK(decodeSensorReport(b65).error == DecodeError::kTooLong);
    b[0] = 2;
    CHECK(decodeSensorReport(b).error == DecodeError::kWrongId);
    CHECK(decodeSensorReport(std::span<const std::uint8_t>()).error == DecodeError::kEmpty);
    CHECK(std::string(describe(DecodeError::kTooShort)).find("62") != std::string::npos);
}

TEST_CASE("sensor report encoding round-trips, stale slots included", "[device][decode]") {
    SensorReport r;
    r.sample_count = 1;
    r.timestamp_ms = 65535;
    r.last_command_id = 7;
    r.temperature_centi_c = -1234;
    r.slots[0].accel = {1048575, -1048576, 12345};
    r.slots[0].gyro = {-1, 0, 1};
    r.slots[2].gyro = {555, 666, 777};  // stale bytes from an earlier report
    r.mag_fields = {-32768, 32767, 0};
    const auto bytes = encodeSensorReport(r);
    const DecodeResult d = decodeSensorReport(bytes);
    REQUIRE(d.report);
    CHECK(d.report->slots[0].accel == r.slots[0].accel);
    CHECK(d.report->slots[0].gyro == r.slots[0].gyro);
    CHECK(d.report->slots[2].gyro == r.slots[2].gyro);
    CHECK(d.report->mag_fields == r.mag_fields);
    CHECK(d.report->temperature_centi_c == -1234);
}

TEST_CASE("feature reports have the documented bytes", "[device][decode]") {
    CHECK(encodeKeepAlive({0x1234, 10000}) == std::vector<std::uint8_t>{8, 0x34, 0x12, 0x10, 0x27});
    CHECK(encodeRange({3, 8, 2000, 2500}) == std::vector<std::uint8_t>{4, 3, 0, 8, 0xD0, 0x07, 0xC4, 0x09});
    CHECK(encodeConfig({9, 0x2C, 0, 1000}) == std::vector<std::uint8_t>{2, 9, 0, 0x2C, 0, 0xE8, 0x03});

    const std::vector<std::uint8_t> cfg{2, 1, 0, 0x6C, 1, 0xE8, 0x03};
    auto c = decodeConfig(cfg);
    REQUIRE(c);
    CHECK(c->flags == 0x6C);
    CHECK((c->flags & config_flags::kSensorCoordinates) != 0);
    CHECK(c->reportRateHz() == Approx(500.0));
    CHECK(c->sample_rate_hz == 1000);
    CHECK_FALSE(decodeConfig(std::vector<std::uint8_t>{2, 1, 0}));  // short
    CHECK_FALSE(decodeRange(std::vector<std::uint8_t>(8, 0)));      // wrong ID

    // Display info: the firmware defaults, with K[0] = 1.0f (0x3F800000, little-endian) at offset 32.
    std::vector<std::uint8_t> di(56, 0);
    di[0] = 9;
    di[3] = 1;
    di[4] = 0x00;
    di[5] = 0x05;  // 1280
    di[6] = 0x20;
    di[7] = 0x03;  // 800
    di[8] = 0x00;
    di[9] = 0x49;
    di[10] = 0x02;  // 149760 um
    di[20] = 0xDC;
    di[21] = 0xF7;  // 63452 um
    di[32] = 0x00;
    di[33] = 0x00;
    di[34] = 0x80;
    di[35] = 0x3F;
    auto d = decodeDisplayInfo(di);
    REQUIRE(d);
    CHECK(d->h_resolution == 1280);
    CHECK(d->v_resolution == 800);
    CHECK(d->h_screen_size_um == 149760);
    CHECK(d->lens_separation_um == 63452);
    CHECK(d->distortion_k[0] == 1.0f);
    CHECK(encodeDisplayInfo(*d) == di);

    SerialReport s{5, "ABC123456789"};
    auto sb = encodeSerial(s);
    CHECK(sb.size() == 15);
    CHECK(decodeSerial(sb)->serial == "ABC123456789");

    CalibrationReport cal;
    cal.accel_offset = {100, -200, 300};
    cal.gyro_matrix[1] = {0, 10485, -5};
    cal.temperature_centi_c = 2500;
    auto cb = encodeCalibration(cal);
    CHECK(cb.size() == 69);
    auto cal2 = decodeCalibration(cb);
    REQUIRE(cal2);
    CHECK(cal2->accel_offset == cal.accel_offset);
    CHECK(cal2->gyro_matrix[1] == cal.gyro_matrix[1]);
    CHECK(cal2->gyroScale()(1, 1) == Approx(1.0 + 10485.0 / 1048575.0));
    CHECK(cal2->temperature_centi_c == 2500);
}

TEST_CASE("optics derived from the DK1's display info match the SDK's numbers", "[device][decode]") {
    const DerivedOptics o = deriveOptics(DisplayInfoReport{});
    CHECK(o.lens_center_offset == Approx(0.15198).margin(1e-4));
    CHECK(o.distortion_scale == Approx(1.7146).margin(1e-3));
    CHECK(o.fov_y_deg == Approx(125.9).margin(0.1));
    CHECK_FALSE(o.uses_report_distortion);
    CHECK(o.eye_to_screen_m == Approx(0.041));
}
