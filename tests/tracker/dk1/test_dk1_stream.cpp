// The DK1 sample stream: timestamps, wraps, lost samples, averaged slots, the firmware's 254-sample reset.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tests/tracker/dk1/test_generators.hpp"
#include "tracker/dk1/dk1_stream.hpp"
#include "tracker/emulator/dk1_firmware.hpp"

using namespace riftlab::tracker;
using namespace riftlab::tracker::dk1;

namespace {

// A report with count samples whose gyro x is (first + k) counts for slot k and accel y = 1 g.
std::vector<std::uint8_t> report(std::uint16_t ts, std::uint8_t count, std::int32_t first = 0) {
    SensorReport r;
    r.sample_count = count;
    r.timestamp_ms = ts;
    for (std::size_t k = 0; k < 3; ++k) {
        r.slots[k].accel = {0, 98067, 0};
        r.slots[k].gyro = {first + static_cast<std::int32_t>(k), 0, 0};
    }
    const auto a = encodeSensorReport(r);
    return {a.begin(), a.end()};
}

}  // namespace

TEST_CASE("unwrapDeltaMs picks the wrap count from the host's elapsed time", "[device][timestamp]") {
    CHECK(unwrapDeltaMs(65535, 0, -1.0) == 1);
    CHECK(unwrapDeltaMs(100, 99, -1.0) == 65535);
    CHECK(unwrapDeltaMs(100, 101, 1.0) == 1);
    CHECK(unwrapDeltaMs(100, 101, 65537.0) == 65537);  // one full wrap passed while nothing arrived
    CHECK(unwrapDeltaMs(100, 101, 2.0 * 65536.0 + 3.0) == 2 * 65536 + 1);
}

TEST_CASE("consecutive reports across the 16-bit wrap give 1 ms steps and no loss", "[device][timestamp]") {
    Dk1StreamDecoder dec;
    std::vector<Dk1Sample> out;
    std::uint16_t ts = 65530;
    for (int i = 0; i < 12; ++i) {
        REQUIRE(dec.addReport(report(ts, 1), 1.0 + i * 1e-3, out));
        ts = static_cast<std::uint16_t>(ts + 1);
    }
    REQUIRE(out.size() == 12);
    for (std::size_t i = 1; i < out.size(); ++i) CHECK(out[i].sample.t_s - out[i - 1].sample.t_s == Approx(1e-3));
    CHECK(dec.counters().lost_samples == 0);
    CHECK(dec.counters().wraps == 1);
    CHECK(out.front().sample.t_s == Approx(1.0));  // the first session starts at the host clock's ms
}

TEST_CASE("a gap larger than the previous count is lost, counted and bridged", "[device][timestamp]") {
    for (const bool per_tick : {true, false}) {
        StreamParams p;
        p.per_tick_samples = per_tick;
        Dk1StreamDecoder dec(p);
        std::vector<Dk1Sample> out;
        REQUIRE(dec.addReport(report(100, 2, 10), 0.1015, out));  // ticks 100, 101
        REQUIRE(dec.addReport(report(102, 1, 20), 0.1025, out));  // tick 102: contiguous (gap == previous count)
        REQUIRE(dec.addReport(report(106, 2, 40), 0.1075, out));  // ticks 106, 107: 103..105 lost
        CHECK(dec.counters().lost_samples == 3);
        CHECK(dec.counters().gaps == 1);
        if (per_tick) {
            // One interpolated sample per lost tick, 1 ms apart, between gyro 20 (tick 102) and 40 (tick 106).
            REQUIRE(out.size() == 8);
            for (int k = 0; k < 3; ++k) {
                const Dk1Sample& b = out[static_cast<std::size_t>(3 + k)];
                CHECK(b.kind == SampleKind::kBridged);
                CHECK(b.span_ms == 1);
                CHECK(b.sample.t_s - out[2].sample.t_s == Approx((k + 1) * 1e-3));
                CHECK(b.sample.gyro_imu.x() == Approx((20 + 5 * (k + 1)) * 1e-4));
            }
            CHECK(out[6].sample.t_s - out[5].sample.t_s == Approx(1e-3));
        } else {
            REQUIRE(out.size() == 6);
            const Dk1Sample& bridge = out[3];
            CHECK(bridge.kind == SampleKind::kBridged);
            CHECK(bridge.span_ms == 3);
            CHECK(bridge.sample.t_s - out[2].sample.t_s == Approx(3e-3));         // ends where the gap ends
            CHECK(bridge.sample.gyro_imu.x() == Approx(0.5 * (20 + 40) * 1e-4));  // mean of the neighbours
            CHECK(out[4].sample.t_s - bridge.sample.t_s == Approx(1e-3));
        }
        CHECK(out.back().sample.gyro_imu.x() == Approx(41e-4));
    }
}

TEST_CASE("an averaged slot ends count - 3 ticks after the timestamp", "[device][timestamp]") {
    for (const bool per_tick : {true, false}) {
        StreamParams p;
        p.per_tick_samples = per_tick;
        Dk1StreamDecoder dec(p);
        std::vector<Dk1Sample> out;
        REQUIRE(dec.addReport(report(500, 1), 0.5005, out));
        REQUIRE(dec.addReport(report(501, 7, 9), 0.5075, out));  // ticks 501..507: slot 0 = mean of 501..505
        const std::size_t n_avg = per_tick ? 5 : 1;
        REQUIRE(out.size() == 1 + n_avg + 2);
        for (std::size_t k = 0; k < n_avg; ++k) {
            const Dk1Sample& a = out[1 + k];
            CHECK(a.kind == SampleKind::kAveraged);
            CHECK(a.mean_of_ms == 5);
            CHECK(a.span_ms == (per_tick ? 1 : 5));
            CHECK(a.sample.gyro_imu.x() == Approx(9e-4));
            CHECK(a.sample.t_s - out[0].sample.t_s == Approx((per_tick ? k + 1.0 : 5.0) * 1e-3));
            CHECK(a.sample.t_s + a.mean_end_ms * 1e-3 - out[0].sample.t_s == Approx(5e-3));  // the mean ends at 505
        }
        CHECK(out[n_avg + 1].sample.t_s - out[0].sample.t_s == Approx(6e-3));
        CHECK(out[n_avg + 2].sample.t_s - out[0].sample.t_s == Approx(7e-3));
        CHECK(dec.counters().lost_samples == 0);
        CHECK(dec.counters().measured_ticks == 8);
    }
}

TEST_CASE("stale bytes in unused slots never become samples", "[device][decode]") {
    Dk1StreamDecoder dec;
    std::vector<Dk1Sample> out;
    auto b = report(10, 1, 77);  // slots 1 and 2 carry gyro 78, 79: stale
    REQUIRE(dec.addReport(b, 0.0105, out));
    REQUIRE(out.size() == 1);
    CHECK(out[0].sample.gyro_imu.x() == Approx(77e-4));
}

TEST_CASE("malformed reports are counted with their reason and do not disturb the stream", "[device][decode]") {
    Dk1StreamDecoder dec;
    std::vector<Dk1Sample> out;
    REQUIRE(dec.addReport(report(10, 1), 0.0105, out));
    auto shorty = report(11, 1);
    shorty.resize(30);
    CHECK_FALSE(dec.addReport(shorty, 0.0115, out));
    CHECK(dec.counters().last_error == DecodeError::kTooShort);
    REQUIRE(dec.addReport(report(11, 1), 0.0116, out));
    CHECK(dec.counters().rejected_reports == 1);
    CHECK(dec.counters().lost_samples == 0);
    CHECK(out.size() == 2);
}

TEST_CASE("a reconnect continues the timeline on the 1 ms lattice and bridges the gap", "[device][timestamp]") {
    Dk1StreamDecoder dec;
    std::vector<Dk1Sample> out;
    for (int i = 0; i < 2000; ++i)
        REQUIRE(dec.addReport(report(static_cast<std::uint16_t>(5000 + i), 1), 2.0 + i * 1e-3 + 0.0002, out));
    const double last = out.back().sample.t_s;
    dec.beginSession();
    // The device rebooted: timestamps restart at 0. 0.3 s later (host clock), first report.
    REQUIRE(dec.addReport(report(0, 1), 2.0 + 1999e-3 + 0.3 + 0.0004, out));
    const Dk1Sample& first = out.back();
    CHECK(first.session == 1);
    CHECK(first.sample.t_s - last == Approx(0.3).margin(1e-9));
    CHECK(out[out.size() - 2].kind == SampleKind::kBridged);
    CHECK(out[out.size() - 2].sample.t_s == Approx(first.sample.t_s - 1e-3));
    CHECK(dec.counters().lost_samples == 299);
    CHECK(dec.counters().sessions == 2);
}

TEST_CASE("a timestamp discontinuity re-anchors to the host clock; a real stall longer than a wrap does not",
          "[device][timestamp]") {
    // 1 kHz reports, one sample each, arriving 0.2 ms after their tick; returns the next tick.
    auto feed = [](Dk1StreamDecoder& dec, std::vector<Dk1Sample>& out, std::uint16_t ts, double& host, int n) {
        for (int i = 0; i < n; ++i) {
            host += 1e-3;
            REQUIRE(dec.addReport(report(ts, 1), host, out));
            ts = static_cast<std::uint16_t>(ts + 1);
        }
        return ts;
    };
    auto monotonic_on_host = [](const std::vector<Dk1Sample>& out) {
        long bad = 0;
        for (std::size_t i = 1; i < out.size(); ++i) {
            if (!(out[i].sample.t_s > out[i - 1].sample.t_s)) ++bad;
            if (std::abs(out[i].sample.host_t_s - (out[i].arrival_host_s - 2e-4)) > 2e-3) ++bad;
        }
        return bad;
    };
    SECTION("the counter steps back 500 ms while the host sees 2 ms") {
        Dk1StreamDecoder dec;
        std::vector<Dk1Sample> out;
        double host = 5.0002;
        std::uint16_t ts = feed(dec, out, 65400, host, 300);  // crosses the wrap: 1 wrap
        const double t_before = out.back().sample.t_s;
        host += 1e-3;  // one report lost on the way
        ts = static_cast<std::uint16_t>(ts + 1 - 500);
        feed(dec, out, ts, host, 300);
        CHECK(dec.counters().timestamp_discontinuities == 1);
        CHECK(dec.counters().wraps == 1);
        CHECK(dec.counters().sessions == 1);
        CHECK(dec.counters().lost_samples == 1);  // the one report the host time says is missing, not 65k
        REQUIRE(out.size() == 601);
        CHECK(out[300].kind == SampleKind::kBridged);
        CHECK(out[301].sample.t_s - t_before == Approx(2e-3).margin(1e-9));
        CHECK(out.back().sample.t_s - t_before == Approx(0.301).margin(1e-9));
        CHECK(monotonic_on_host(out) == 0);
    }
    SECTION("the counter leaps 10 s ahead while the host sees 1 ms") {
        Dk1StreamDecoder dec;
        std::vector<Dk1Sample> out;
        double host = 2.0002;
        std::uint16_t ts = feed(dec, out, 100, host, 300);
        const double t_before = out.back().sample.t_s;
        feed(dec, out, static_cast<std::uint16_t>(ts + 10000), host, 300);
        CHECK(dec.counters().timestamp_discontinuities == 1);
        CHECK(dec.counters().lost_samples == 0);
        CHECK(out.back().sample.t_s - t_before == Approx(0.300).margin(1e-9));
        CHECK(monotonic_on_host(out) == 0);
    }
    SECTION("a stall of 70 s on both clocks (longer than a wrap) stays a counted gap") {
        Dk1StreamDecoder dec;
        std::vector<Dk1Sample> out;
        double host = 1.0002;
        std::uint16_t ts = feed(dec, out, 1000, host, 300);
        const double t_before = out.back().sample.t_s;
        host += 70.0 - 1e-3;
        ts = static_cast<std::uint16_t>(ts + 70000 - 1);
        feed(dec, out, ts, host, 300);
        CHECK(dec.counters().timestamp_discontinuities == 0);
        CHECK(dec.counters().wraps == 1);
        CHECK(dec.counters().lost_samples == 70000 - 1 + 1);  // plus slot 0 of the first report after the jump
        CHECK(out.back().sample.t_s - t_before == Approx(70.299).margin(1e-9));
        CHECK(monotonic_on_host(out) == 0);
    }
}

TEST_CASE("the firmware's 254-sample reset: the zero-filled slot never reaches the tracker", "[device][timestamp]") {
    riftlab::test::SmoothRotationGenerator gen;
    emulator::Dk1Firmware fw;
    fw.setFeature(encodeConfig(ConfigReport{1, 0x2C, 0, 1000}));  // 1000 Hz
    Dk1StreamDecoder dec;
    std::vector<Dk1Sample> out;
    long ticks = 0;
    auto run = [&](int n, bool host_reads) {
        for (int i = 0; i < n; ++i) {
            const ImuSample s = gen.next();
            ++ticks;
            if (auto rep = fw.tick(s, host_reads)) REQUIRE(dec.addReport(*rep, s.t_s + 1e-4, out));
        }
    };
    run(100, true);
    run(300, false);  // the host stops reading: 254 accumulate, then the reset
    run(100, true);
    CHECK(fw.counters().resets_254 == 1);
    CHECK(dec.counters().corrupt_slots >= 1);
    for (const Dk1Sample& s : out) CHECK(s.sample.accel_imu.norm() > 9.0);  // no zero (or half) accel sample
    // Every tick from the first delivered to the last is either measured or counted lost.
    const long span = std::lround((out.back().sample.t_s - out.front().sample.t_s) * 1000.0) + 1;
    CHECK(dec.counters().measured_ticks + dec.counters().lost_samples == span);
    CHECK(dec.counters().lost_samples >= 253);
}

TEST_CASE("firmware that ignored HMD mode is remapped on the host", "[device][decode]") {
    // Sensor coordinates: the firmware sends accel/gyro (x, z, -y) and mag fields (f0, f2, -f1) of the HMD values.
    SensorReport r;
    r.sample_count = 1;
    r.timestamp_ms = 7;
    r.slots[0].accel = {1000, 3000, -2000};  // HMD (1000, 2000, 3000)
    r.slots[0].gyro = {10, 30, -20};         // HMD (10, 20, 30)
    r.mag_fields = {100, 200, -300};         // HMD fields (x, z, y) = (100, 300, 200): mag (100, 200, 300)
    const auto bytes = encodeSensorReport(r);
    StreamParams p;
    p.sensor_coordinates = true;
    Dk1StreamDecoder dec(p);
    std::vector<Dk1Sample> out;
    REQUIRE(dec.addReport(bytes, 0.0075, out));
    REQUIRE(out.size() == 1);
    CHECK(out[0].sample.accel_imu.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
    CHECK(out[0].sample.gyro_imu.isApprox(Eigen::Vector3d(0.001, 0.002, 0.003)));
    CHECK(out[0].sample.mag_imu.isApprox(Eigen::Vector3d(0.01, 0.02, 0.03)));
}
