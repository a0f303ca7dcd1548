// Writes the DK1 seed corpora (tests/fuzz/corpus/fuzz_dk1_*/) from the protocol's own encoders. Not part of the
// build; run by hand when the protocol changes:
//   g++ -std=c++20 -I. -I/usr/include/eigen3 tests/fuzz/make_dk1_seeds.cpp tracker/dk1/dk1_protocol.cpp \
//       -o /tmp/make_dk1_seeds && /tmp/make_dk1_seeds tests/fuzz/corpus
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "tracker/dk1/dk1_protocol.hpp"

namespace dk1 = riftlab::tracker::dk1;

namespace {

void put(const std::string& dir, const std::string& name, const std::vector<std::uint8_t>& b) {
    std::ofstream out(dir + "/" + name, std::ios::binary);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::vector<std::uint8_t> sensor(int count, std::int32_t value, std::uint16_t ts) {
    dk1::SensorReport r;
    r.sample_count = static_cast<std::uint8_t>(count);
    r.timestamp_ms = ts;
    r.last_command_id = 7;
    r.temperature_centi_c = 3150;
    for (int i = 0; i < 3; ++i) {
        r.slots[i].accel = {value, -value / 2, 98066};
        r.slots[i].gyro = {-value, value / 3, 123 * i};
    }
    r.mag_fields = {1200, -2500, 3400};
    const auto a = dk1::encodeSensorReport(r);
    return {a.begin(), a.end()};
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_dk1_seeds CORPUS_DIR\n");
        return 2;
    }
    const std::string in = std::string(argv[1]) + "/fuzz_dk1_input_report";
    const std::string fe = std::string(argv[1]) + "/fuzz_dk1_feature_reports";
    put(in, "count1.bin", sensor(1, 1000, 10));
    put(in, "count2.bin", sensor(2, -5000, 65535));
    put(in, "count3.bin", sensor(3, 20000, 200));
    put(in, "count4_averaged.bin", sensor(4, 100, 300));
    put(in, "count0.bin", sensor(0, 0, 0));
    put(in, "count255.bin", sensor(255, 7, 40000));
    put(in, "max21.bin", sensor(3, dk1::kMax21, 1));
    put(in, "min21.bin", sensor(3, dk1::kMin21, 2));
    auto padded = sensor(3, 42, 5);
    padded.resize(64, 0);
    put(in, "padded64.bin", padded);
    auto shorter = sensor(3, 42, 5);
    shorter.resize(61);
    put(in, "short61.bin", shorter);
    auto longer = sensor(3, 42, 5);
    longer.resize(65, 0xff);
    put(in, "long65.bin", longer);

    put(fe, "config.bin", dk1::encodeConfig(dk1::ConfigReport{}));
    dk1::RangeReport range;
    range.mag_range_mgauss = 2500;
    put(fe, "range.bin", dk1::encodeRange(range));
    put(fe, "keepalive.bin", dk1::encodeKeepAlive(dk1::KeepAliveReport{}));
    dk1::DisplayInfoReport disp;
    disp.distortion_type = 2;
    disp.distortion_k = {1.0f, 0.22f, 0.24f, 0.0f, 0.0f, 0.0f};
    put(fe, "display_info_k.bin", dk1::encodeDisplayInfo(disp));
    put(fe, "display_info.bin", dk1::encodeDisplayInfo(dk1::DisplayInfoReport{}));
    dk1::CalibrationReport cal;
    cal.accel_offset = {10, -20, 30};
    cal.gyro_matrix[0][0] = 1000;
    put(fe, "calibration.bin", dk1::encodeCalibration(cal));
    dk1::SerialReport serial;
    serial.serial = "RIFTLAB00042";
    put(fe, "serial.bin", dk1::encodeSerial(serial));
    return 0;
}
