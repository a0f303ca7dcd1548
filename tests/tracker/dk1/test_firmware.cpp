// The DK1 firmware emulator: quantisation with carried remainders, averaging, 220 Hz mag, keep-alive, features.
#include <catch2/catch.hpp>
#include <vector>

#include "tests/tracker/dk1/test_generators.hpp"
#include "tracker/dk1/dk1_protocol.hpp"
#include "tracker/emulator/dk1_firmware.hpp"

using namespace riftlab;
using namespace riftlab::tracker;
using namespace riftlab::tracker::dk1;
using emulator::Dk1Firmware;

namespace {

class ConstantGenerator : public sim::SampleGenerator {
public:
    ImuSample s;
    ImuSample next() override {
        ++i_;
        s.t_s = i_ * 1e-3;
        return s;
    }
    double periodS() const override { return 1e-3; }

private:
    long i_ = 0;
};

void setRate1000(Dk1Firmware& fw) { fw.setFeature(encodeConfig(ConfigReport{1, 0x2C, 0, 1000})); }

}  // namespace

TEST_CASE("firmware quantises to 1e-4 units and carries the rounding remainder", "[device][emulator]") {
    ConstantGenerator gen;
    gen.s.gyro_imu = Eigen::Vector3d(0.00005, -0.00013, 0.0);  // 0.5 and -1.3 counts
    gen.s.accel_imu = Eigen::Vector3d(0.0, kStandardGravity, 0.0);
    Dk1Firmware fw;
    setRate1000(fw);
    long sum_x = 0, sum_y = 0;
    int n = 0;
    for (int i = 0; i < 1000; ++i) {
        auto rep = fw.tick(gen.next(), true);
        REQUIRE(rep);
        auto d = decodeSensorReport(*rep);
        REQUIRE(d.report);
        REQUIRE(d.report->sample_count == 1);
        const auto g = d.report->slots[0].gyro;
        CHECK(std::abs(g[0] - 0.5) <= 0.5 + 1e-9);  // each value within one count of the truth
        sum_x += g[0];
        sum_y += g[1];
        ++n;
    }
    // Carried remainders: the sum stays within one count of the true sum (naive rounding would give 0 or 1000).
    CHECK(std::abs(sum_x - 500) <= 1);
    CHECK(std::abs(sum_y + 1300) <= 1);
}

TEST_CASE("firmware averages into slot 0 when the host does not read, keeping the two newest raw",
          "[device][emulator]") {
    riftlab::test::SmoothRotationGenerator gen(3.0);
    Dk1Firmware fw;
    setRate1000(fw);
    std::vector<ImuSample> in;
    std::optional<std::array<std::uint8_t, kSensorReportSize>> rep;
    for (int i = 0; i < 9; ++i) {
        in.push_back(gen.next());
        rep = fw.tick(in.back(), i == 8);  // the host takes a report only at the ninth tick
    }
    REQUIRE(rep);
    auto d = decodeSensorReport(*rep);
    REQUIRE(d.report);
    CHECK(d.report->sample_count == 9);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = 0; i < 7; ++i) mean += in[static_cast<std::size_t>(i)].gyro_imu / 7.0;
    CHECK((d.report->gyro(0) - mean).cwiseAbs().maxCoeff() <= 1.0001e-4);
    CHECK((d.report->gyro(1) - in[7].gyro_imu).cwiseAbs().maxCoeff() <= 1.0001e-4);
    CHECK((d.report->gyro(2) - in[8].gyro_imu).cwiseAbs().maxCoeff() <= 1.0001e-4);
}

TEST_CASE("firmware magnetometer: X,Z,Y field order, 220 Hz repeats, int16 wrap", "[device][emulator]") {
    ConstantGenerator gen;
    gen.s.accel_imu = Eigen::Vector3d(0.0, kStandardGravity, 0.0);
    Dk1Firmware fw;
    setRate1000(fw);
    fw.setFeature(encodeRange(RangeReport{2, 4, 1000, 8100}));
    int changes = 0;
    Eigen::Vector3d last(1e9, 0, 0);
    for (int i = 0; i < 1000; ++i) {
        gen.s.mag_imu = Eigen::Vector3d(0.1 + i * 1e-3, 0.2, -0.3);
        auto d = decodeSensorReport(*fw.tick(gen.next(), true));
        REQUIRE(d.report);
        const Eigen::Vector3d m = d.report->mag();
        if (m.x() != last.x()) ++changes;
        last = m;
        CHECK(d.report->mag_fields[1] == -3000);  // field 1 carries z
        CHECK(d.report->mag_fields[2] == 2000);   // field 2 carries y
    }
    CHECK(changes >= 219);
    CHECK(changes <= 221);
    // 4 gauss = 40000 counts does not fit an int16: it wraps (the firmware casts without clamping).
    gen.s.mag_imu = Eigen::Vector3d(4.0, 0.0, 0.0);
    for (int i = 0; i < 10; ++i) {
        auto d = decodeSensorReport(*fw.tick(gen.next(), true));
        last = d.report->mag();
    }
    CHECK(last.x() < 0.0);
}

TEST_CASE("firmware stops streaming without a SET_FEATURE for the keep-alive interval", "[device][emulator]") {
    riftlab::test::SmoothRotationGenerator gen;
    Dk1Firmware fw;
    setRate1000(fw);
    fw.setFeature(encodeKeepAlive(KeepAliveReport{3, 2000}));
    int reports = 0;
    for (int i = 0; i < 5000; ++i) reports += fw.tick(gen.next(), true) ? 1 : 0;
    CHECK(reports == 2000);
    CHECK_FALSE(fw.streaming());
    CHECK(fw.counters().keepalive_stops == 1);
    fw.setFeature(encodeKeepAlive(KeepAliveReport{4, 2000}));  // any SET resumes
    CHECK(fw.tick(gen.next(), true).has_value());
}

TEST_CASE("firmware answers feature reports as the DK1 does", "[device][emulator]") {
    emulator::FirmwareParams p;
    p.serial = "ABCDEFGH1234";
    Dk1Firmware fw(p);
    std::vector<std::uint8_t> buf(69, 0);
    buf[0] = 2;
    REQUIRE(fw.getFeature(buf) == 7);
    auto cfg = decodeConfig(std::span<const std::uint8_t>(buf.data(), 7));
    REQUIRE(cfg);
    CHECK(cfg->flags ==
          (config_flags::kUseCalibration | config_flags::kAutoCalibration | config_flags::kCommandKeepAlive));
    CHECK(cfg->packet_interval == 1);  // boot default: 500 Hz

    // Bit 7 is not stored; the sample rate is read-only; the reply echoes the SET's command ID.
    fw.setFeature(encodeConfig(ConfigReport{0x4242, 0xA4, 0, 250}));
    buf[0] = 2;
    fw.getFeature(buf);
    cfg = decodeConfig(std::span<const std::uint8_t>(buf.data(), 7));
    CHECK(cfg->flags == 0x24);
    CHECK(cfg->sample_rate_hz == 1000);
    CHECK(cfg->command_id == 0x4242);

    // Range values snap up to the next supported one.
    fw.setFeature(encodeRange(RangeReport{5, 3, 900, 2000}));
    buf[0] = 4;
    fw.getFeature(buf);
    auto r = decodeRange(std::span<const std::uint8_t>(buf.data(), 8));
    CHECK(r->accel_range_g == 4);
    CHECK(r->gyro_range_deg_s == 1000);
    CHECK(r->mag_range_mgauss == 2500);

    buf[0] = 10;
    REQUIRE(fw.getFeature(buf) == 15);
    CHECK(decodeSerial(std::span<const std::uint8_t>(buf.data(), 15))->serial == "ABCDEFGH1234");
    buf[0] = 9;
    REQUIRE(fw.getFeature(buf) == 56);
    CHECK(decodeDisplayInfo(std::span<const std::uint8_t>(buf.data(), 56))->h_resolution == 1280);
    buf[0] = 3;
    CHECK(fw.getFeature(buf) == 69);
    buf[0] = 42;
    CHECK(fw.getFeature(buf) == -1);
    CHECK(fw.setFeature(std::vector<std::uint8_t>{8, 1}) == -1);  // too short
}

TEST_CASE("the converted-sample hook sees exactly the packed values at 1 kHz and changes no byte",
          "[device][emulator]") {
    riftlab::test::SmoothRotationGenerator gen_a(2.0), gen_b(2.0);
    emulator::FirmwareParams with_hook;
    std::vector<emulator::ConvertedSample> seen;
    with_hook.on_converted_sample = [&](const emulator::ConvertedSample& c) { seen.push_back(c); };
    Dk1Firmware fw(with_hook), plain;
    setRate1000(fw);
    setRate1000(plain);
    for (int i = 0; i < 2000; ++i) {
        const ImuSample in = gen_a.next();
        auto rep = fw.tick(in, true);
        auto rep_plain = plain.tick(gen_b.next(), true);
        REQUIRE(rep);
        REQUIRE(rep_plain);
        CHECK(*rep == *rep_plain);
        REQUIRE(seen.size() == static_cast<std::size_t>(i + 1));
        const emulator::ConvertedSample& c = seen.back();
        CHECK(c.streamed);
        CHECK(c.sample.t_s == in.t_s);
        auto d = decodeSensorReport(*rep);
        REQUIRE(d.report);
        REQUIRE(d.report->sample_count == 1);
        CHECK(c.timestamp_ms == d.report->timestamp_ms);
        const auto& w = d.report->slots[0];
        for (int k = 0; k < 3; ++k) {
            const auto ku = static_cast<std::size_t>(k);
            CHECK(std::lround(c.sample.accel_imu[k] * 1e4) == w.accel[ku]);
            CHECK(std::lround(c.sample.gyro_imu[k] * 1e4) == w.gyro[ku]);
        }
        // Mag registers in the chip's X, Z, Y order.
        CHECK(std::lround(c.sample.mag_imu.x() * 1e4) == d.report->mag_fields[0]);
        CHECK(std::lround(c.sample.mag_imu.z() * 1e4) == d.report->mag_fields[1]);
        CHECK(std::lround(c.sample.mag_imu.y() * 1e4) == d.report->mag_fields[2]);
        CHECK(std::lround(c.sample.temperature_c * 100.0) == d.report->temperature_centi_c);
        // Converted values are the source to within one count (rounding with carry) and 220 Hz hold for the mag.
        CHECK((c.sample.gyro_imu - in.gyro_imu).cwiseAbs().maxCoeff() <= 1.0001e-4);
    }
}
