// Fault injection at the DK1 stream decoder (tracker/dk1/dk1_stream): reports of every length, sample counts 0 and
// 255, timestamps jumping forward and back, garbage bursts. Each asserts the exact outcome: rejected and counted,
// or accepted with the samples' times strictly increasing on the 1 ms lattice, and the tracker fed the result
// finite and unit-length.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tests/reliability/reliability_support.hpp"
#include "tracker/dk1/dk1_protocol.hpp"
#include "tracker/dk1/dk1_stream.hpp"
#include "tracker/tracker.hpp"

namespace {

using riftlab::test::isFiniteUnit;
namespace dk1 = riftlab::tracker::dk1;

// A report as the firmware builds it: count samples, the oldest at tick ts; values of a head at rest, turning slowly.
std::vector<std::uint8_t> report(int count, std::uint16_t ts) {
    dk1::SensorReport r;
    r.sample_count = static_cast<std::uint8_t>(count);
    r.timestamp_ms = ts;
    r.temperature_centi_c = 3000;
    for (auto& slot : r.slots) {
        slot.accel = {120, 98000, -300};  // 1e-4 m/s^2: about +g along +Y
        slot.gyro = {0, 1000, 0};         // 1e-4 rad/s: 0.1 rad/s about +Y
    }
    r.mag_fields = {500, -2000, -4000};  // 1e-4 gauss, (x, z, y) order on the wire
    const auto a = dk1::encodeSensorReport(r);
    return {a.begin(), a.end()};
}

// Feeds a decoder's output to a tracker and checks the time order and the orientation.
struct Sink {
    riftlab::tracker::Tracker tracker;
    double last_t = -1e300;
    long samples = 0, not_increasing = 0, off_lattice = 0;
    void take(const std::vector<dk1::Dk1Sample>& out) {
        for (const dk1::Dk1Sample& s : out) {
            if (!(s.sample.t_s > last_t)) ++not_increasing;
            const double ms = s.sample.t_s * 1e3;
            if (std::abs(ms - std::round(ms)) > 1e-6) ++off_lattice;
            last_t = s.sample.t_s;
            tracker.addSample(s.sample);
            ++samples;
        }
    }
    bool healthy() const {
        return not_increasing == 0 && off_lattice == 0 && isFiniteUnit(tracker.fusion().worldFromImu()) &&
               tracker.diagnostics().fusion.rejected_samples == 0;
    }
};

// Normal stream: one sample per report, 1 ms apart, from tick ts0; returns the next tick.
std::uint16_t stream(dk1::Dk1StreamDecoder& d, Sink& sink, std::uint16_t ts0, double& host_s, int reports) {
    std::vector<dk1::Dk1Sample> out;
    std::uint16_t ts = ts0;
    for (int i = 0; i < reports; ++i) {
        host_s += 1e-3;
        out.clear();
        REQUIRE(d.addReport(report(1, ts), host_s, out));
        sink.take(out);
        ts = static_cast<std::uint16_t>(ts + 1);
    }
    return ts;
}

}  // namespace

TEST_CASE("stream fault: reports of every wrong length are rejected with the reason and counted",
          "[reliability][device]") {
    dk1::Dk1StreamDecoder d;
    Sink sink;
    double host = 1.0;
    std::uint16_t ts = stream(d, sink, 100, host, 10);
    std::vector<dk1::Dk1Sample> out;
    long expected_rejected = 0;
    for (std::size_t len = 0; len <= 200; ++len) {
        std::vector<std::uint8_t> b = report(1, ts);
        b.resize(len, 0);
        out.clear();
        host += 1e-3;
        const bool ok = d.addReport(b, host, out);
        INFO("length " << len);
        if (len >= dk1::kSensorReportSize && len <= dk1::kSensorReportMaxSize) {
            CHECK(ok);
            CHECK(out.size() == 1);
            ts = static_cast<std::uint16_t>(ts + 1);
        } else {
            CHECK_FALSE(ok);
            CHECK(out.empty());
            ++expected_rejected;
            const dk1::DecodeError want = len == 0                       ? dk1::DecodeError::kEmpty
                                          : len < dk1::kSensorReportSize ? dk1::DecodeError::kTooShort
                                                                         : dk1::DecodeError::kTooLong;
            CHECK(d.counters().last_error == want);
        }
        sink.take(out);
    }
    CHECK(d.counters().rejected_reports == expected_rejected);
    CHECK(expected_rejected == 201 - 3);
    CHECK(d.counters().lost_samples == 0);  // a rejected report carries no samples, so none is missing
    ts = stream(d, sink, ts, host, 10);
    CHECK(sink.samples == 10 + 3 + 10);
    CHECK(sink.healthy());
}

TEST_CASE("stream fault: a burst of garbage (wrong IDs, random bytes) is rejected and counted",
          "[reliability][device]") {
    dk1::Dk1StreamDecoder d;
    Sink sink;
    double host = 1.0;
    std::uint16_t ts = stream(d, sink, 5, host, 50);
    std::vector<dk1::Dk1Sample> out;
    std::uint64_t x = 0x1234567;
    for (int i = 0; i < 500; ++i) {
        std::vector<std::uint8_t> b(62);
        for (auto& v : b) {
            x = x * 6364136223846793005ull + 1442695040888963407ull;
            v = static_cast<std::uint8_t>(x >> 56);
        }
        b[0] = static_cast<std::uint8_t>(2 + i % 200);  // never report 1: garbage of another report ID
        host += 1e-3;
        out.clear();
        CHECK_FALSE(d.addReport(b, host, out));
        CHECK(out.empty());
    }
    CHECK(d.counters().rejected_reports == 500);
    CHECK(d.counters().last_error == dk1::DecodeError::kWrongId);
    // The stream goes on 500 ms later: the 500 ticks the garbage stood for are lost, counted, and bridged. A jump
    // of >= 252 ticks looks like the firmware's 254-sample reset, so slot 0 of the next report is not trusted either
    // (StreamCounters: lost includes corrupt slots): 501 lost. The gap is longer than max_interpolated_gap_s
    // (0.25 s), so it is bridged by one held sample.
    ts = static_cast<std::uint16_t>(ts + 500);
    stream(d, sink, ts, host, 50);
    CHECK(d.counters().lost_samples == 501);
    CHECK(d.counters().corrupt_slots == 1);
    CHECK(d.counters().gaps == 1);
    CHECK(sink.samples == 50 + 1 + 49);
    CHECK(sink.healthy());
}

TEST_CASE("stream fault: sample count 0 gives no sample; 255 gives 255 ticks of samples", "[reliability][device]") {
    dk1::Dk1StreamDecoder d;
    Sink sink;
    double host = 1.0;
    std::uint16_t ts = stream(d, sink, 1000, host, 20);
    std::vector<dk1::Dk1Sample> out;

    host += 1e-3;
    REQUIRE(d.addReport(report(0, ts), host, out));
    CHECK(out.empty());
    CHECK(d.counters().lost_samples == 0);

    // 255 samples accumulated (a host that read nothing for 255 ms): slot 0 is the mean of the oldest 253.
    host += 0.255;
    out.clear();
    const double t_before = sink.last_t;
    REQUIRE(d.addReport(report(255, ts), host, out));
    REQUIRE(out.size() == 255);
    CHECK(out.front().sample.t_s == Approx(t_before + 1e-3).margin(1e-9));  // no tick lost, none repeated
    CHECK(out.back().sample.t_s == Approx(t_before + 255e-3).margin(1e-9));
    long averaged = 0;
    for (const auto& s : out) averaged += s.kind == dk1::SampleKind::kAveraged;
    CHECK(averaged == 253);
    sink.take(out);
    ts = static_cast<std::uint16_t>(ts + 255);
    stream(d, sink, ts, host, 20);
    CHECK(d.counters().lost_samples == 0);
    CHECK(d.counters().corrupt_slots == 0);
    CHECK(sink.samples == 20 + 255 + 20);
    CHECK(sink.healthy());
}

TEST_CASE("stream fault: an averaged slot reaching back over delivered ticks never makes time go back",
          "[reliability][device]") {
    // Found by fuzz_raw_reports (corpus crash-averaged-slot-overlap.raw): a report of count 5, then one of count 255
    // whose timestamp is only 1 ms later. Its averaged slot 0 claims 253 ticks, most of them already delivered.
    dk1::Dk1StreamDecoder d;
    Sink sink;
    double host = 1.0;
    std::uint16_t ts = stream(d, sink, 1000, host, 20);
    std::vector<dk1::Dk1Sample> out;
    host += 5e-3;
    REQUIRE(d.addReport(report(5, ts), host, out));
    sink.take(out);
    ts = static_cast<std::uint16_t>(ts + 1);  // the oldest of the 255 is the second of the 5 already delivered
    host += 1e-3;
    out.clear();
    const auto overlap_before = d.counters().overlap_samples;
    REQUIRE(d.addReport(report(255, ts), host, out));
    sink.take(out);
    CHECK(d.counters().overlap_samples > overlap_before);  // the ticks already delivered are counted, not repeated
    stream(d, sink, static_cast<std::uint16_t>(ts + 255), host, 20);
    CHECK(sink.healthy());
}

TEST_CASE("stream fault: a gap of 94 days is one bridged sample with a positive span", "[reliability][device]") {
    // Found by fuzz_raw_reports (corpus crash-gap-of-94-days.raw): the bridged sample's span in ms overflowed int.
    dk1::Dk1StreamDecoder d;
    Sink sink;
    double host = 1.0;
    std::uint16_t ts = stream(d, sink, 1000, host, 20);
    std::vector<dk1::Dk1Sample> out;
    host += 8.1e6;
    // Slot 0 after such a jump is untrusted (the firmware's 254-reset guard): slots 1 and 2 carry the samples.
    REQUIRE(d.addReport(report(3, ts), host, out));
    REQUIRE_FALSE(out.empty());
    for (const dk1::Dk1Sample& s : out) CHECK(s.span_ms >= 1);
    CHECK(d.counters().lost_samples > 8'000'000'000);
    sink.take(out);
    CHECK(sink.healthy());
}

TEST_CASE("stream fault: the 16-bit timestamp jumping forward is a counted gap, bridged", "[reliability][device]") {
    dk1::Dk1StreamDecoder d;
    Sink sink;
    double host = 1.0;
    std::uint16_t ts = stream(d, sink, 65000, host, 100);  // crosses the 65536 wrap on the way
    // The next report is 5 s of ticks later while the host saw 5 s pass (a stalled bus): 4999 ticks lost.
    host += 5.0;
    ts = static_cast<std::uint16_t>(ts + 4999);
    std::vector<dk1::Dk1Sample> out;
    REQUIRE(d.addReport(report(1, ts), host, out));
    sink.take(out);
    ts = static_cast<std::uint16_t>(ts + 1);
    stream(d, sink, ts, host, 100);
    CHECK(d.counters().wraps == 1);
    CHECK(d.counters().gaps == 1);
    // The one sample after the jump looks like the first after a firmware 254-reset (slot 0 untrusted) and is
    // dropped too: the gap is 4999 + 1 ticks.
    CHECK(d.counters().corrupt_slots == 1);
    CHECK(d.counters().lost_samples == 5000);
    CHECK(sink.samples == 100 + 1 + 100);  // a gap over 0.25 s is bridged by one held sample
    CHECK(sink.healthy());
}

TEST_CASE("stream fault: the timestamp jumping back never makes time go backwards", "[reliability][device]") {
    dk1::Dk1StreamDecoder d;
    Sink sink;
    double host = 1.0;
    std::uint16_t ts = stream(d, sink, 3000, host, 200);
    const double t_before = sink.last_t;
    const double host_before = host;
    // The firmware's counter goes back 100 ms (no USB re-enumeration) while the host sees 1 ms pass.
    ts = static_cast<std::uint16_t>(ts - 100);
    std::vector<dk1::Dk1Sample> out;
    host += 1e-3;
    REQUIRE(d.addReport(report(1, ts), host, out));
    REQUIRE(out.size() == 1);
    const dk1::Dk1Sample first_after = out.front();
    sink.take(out);
    ts = static_cast<std::uint16_t>(ts + 1);
    stream(d, sink, ts, host, 199);
    INFO("lost " << d.counters().lost_samples << " overlap " << d.counters().overlap_samples << " corrupt "
                 << d.counters().corrupt_slots << " gaps " << d.counters().gaps << " discontinuities "
                 << d.counters().timestamp_discontinuities << " last_t " << sink.last_t << " before " << t_before);
    // A timestamp discontinuity: counted, the device timeline re-anchored to the host's elapsed time (1 ms), so
    // nothing is lost, no 65k-tick leap, and the host times from the clock filter stay on the arrivals.
    CHECK(d.counters().timestamp_discontinuities == 1);
    CHECK(d.counters().lost_samples == 0);
    CHECK(d.counters().gaps == 0);
    CHECK(d.counters().wraps == 0);
    CHECK(first_after.sample.t_s - t_before == Approx(1e-3).margin(1e-9));
    CHECK(first_after.sample.host_t_s == Approx(host_before + 1e-3).margin(2e-3));
    CHECK(sink.last_t - t_before == Approx(host - host_before).margin(3e-3));  // 0.2 s on both clocks
    CHECK(sink.samples == 400);
    CHECK(sink.healthy());
}
