// ReplaySource's transport: play / pause / speed / step / seek / loop / end of log, on a 2 s log at 1 kHz.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "app/sources/replay_source.hpp"

using namespace riftlab;
using namespace riftlab::app;

namespace {

tracker::log::ImuLog rampLog(int n, double t0_s) {
    tracker::log::ImuLog log;
    log.name = "ramp";
    for (int i = 0; i < n; ++i) {
        tracker::log::LogRecord r;
        r.sample.t_s = t0_s + 1e-3 * i;
        r.sample.accel_imu = Eigen::Vector3d(0.0, 9.81, 0.0);
        r.sample.gyro_imu = Eigen::Vector3d(0.0, 0.001 * i, 0.0);
        log.records.push_back(r);
    }
    return log;
}

// The caller's clock a hair past now_s: sample times on the 1 ms grid are not exact in binary.
std::vector<tracker::ImuSample> readAt(ReplaySource& s, double now_s) {
    std::vector<tracker::ImuSample> out;
    s.read(now_s + 1e-9, out);
    return out;
}

}  // namespace

TEST_CASE("replay transport: untouched it plays at speed; pause stops samples and the clock", "[app][replay]") {
    auto src = ReplaySource::fromLog(rampLog(2001, 100.0));  // 0 .. 2 s
    REQUIRE(src.ok());
    ReplaySource& s = **src;
    ReplayTransport* t = s.transport();
    REQUIRE(t == &s);
    CHECK(readAt(s, 0.1).size() == 101);  // t = 0 .. 0.100 s (rebased)
    CHECK(t->positionS() == Approx(0.1));
    CHECK(t->clockS() == Approx(0.1));
    t->setPlaying(false);
    CHECK(readAt(s, 0.5).empty());
    CHECK(t->clockS() == Approx(0.1));  // paused: the clock stops, so the sample age stays small
    t->setPlaying(true);
    CHECK(readAt(s, 0.6).size() == 100);  // 0.1 s more of log
    t->setSpeed(2.0);
    CHECK(readAt(s, 0.7).size() == 200);  // 0.1 s of caller time at 2x
    CHECK(t->positionS() == Approx(0.4));
    t->setSpeed(100.0);
    CHECK(t->speed() == ReplayTransport::kMaxSpeed);
    t->setSpeed(0.01);
    CHECK(t->speed() == ReplayTransport::kMinSpeed);
    t->setSpeed(1.0);
    // Step: paused, one frame (the last interval between two reads: 0.1 s) on.
    t->stepFrame();
    CHECK_FALSE(t->playing());
    CHECK(readAt(s, 5.0).size() == 100);
    CHECK(readAt(s, 6.0).empty());
    CHECK_FALSE(t->takeRestart());
}

TEST_CASE("replay transport: seek forward delivers up to there, back starts over; the end pauses", "[app][replay]") {
    auto src = ReplaySource::fromLog(rampLog(2001, 0.0));
    REQUIRE(src.ok());
    ReplaySource& s = **src;
    ReplayTransport& t = *s.transport();
    REQUIRE(readAt(s, 0.2).size() == 201);
    t.seek(1.0);
    std::vector<tracker::ImuSample> out = readAt(s, 0.2);
    REQUIRE(out.size() == 800);  // 0.201 .. 1.000 s
    CHECK(out.back().t_s == Approx(1.0));
    CHECK_FALSE(t.takeRestart());
    t.seek(0.5);  // back: the tracker must start over, the log is delivered again from 0
    CHECK(t.takeRestart());
    CHECK_FALSE(t.takeRestart());  // once
    out = readAt(s, 0.2);
    REQUIRE(out.size() == 501);
    CHECK(out.front().t_s == 0.0);
    CHECK(out.back().t_s == Approx(0.5));
    // The end: everything delivered, paused on the last sample, the clock at the end (sample age 0).
    out = readAt(s, 10.0);
    CHECK(out.size() == 1500);
    CHECK(t.atEnd());
    CHECK(s.finished());
    CHECK_FALSE(t.playing());
    CHECK(t.positionS() == Approx(2.0));
    CHECK(t.clockS() == Approx(2.0));
    CHECK(readAt(s, 20.0).empty());
    CHECK(t.clockS() == Approx(2.0));
    // Play at the end starts again from the beginning.
    t.setPlaying(true);
    CHECK(t.takeRestart());
    CHECK_FALSE(t.atEnd());
    CHECK(readAt(s, 20.1).size() == 101);
}

TEST_CASE("replay transport: loop keeps times increasing; bad seeks are ignored", "[app][replay]") {
    auto src = ReplaySource::fromLog(rampLog(1001, 0.0));  // 1 s
    REQUIRE(src.ok());
    ReplaySource& s = **src;
    ReplayTransport& t = *s.transport();
    t.setLooping(true);
    std::vector<tracker::ImuSample> out = readAt(s, 1.5);
    REQUIRE(out.size() > 1001);
    for (std::size_t i = 1; i < out.size(); ++i) REQUIRE(out[i].t_s > out[i - 1].t_s);
    CHECK_FALSE(t.atEnd());
    CHECK(t.positionS() == Approx(0.499).margin(0.002));
    t.seek(std::nan(""));
    CHECK(t.positionS() == Approx(0.499).margin(0.002));
    CHECK_FALSE(t.takeRestart());
}
