// ReplaySource: a log replayed on the caller's clock, with rebased times, speed, loop and gap counting.
#include <catch2/catch.hpp>

#include "app/sources/replay_source.hpp"

using namespace riftlab;
using namespace riftlab::app;

namespace {

tracker::log::ImuLog makeLog(int n, double t0, double period, int gap_at = -1) {
    tracker::log::ImuLog log;
    double t = t0;
    for (int i = 0; i < n; ++i) {
        tracker::log::LogRecord r;
        r.sample.t_s = t;
        r.sample.gyro_imu.x() = i;
        log.records.push_back(r);
        t += (i == gap_at) ? 5 * period : period;  // a gap of 4 missing samples after gap_at
    }
    return log;
}

}  // namespace

TEST_CASE("replay delivers samples up to now on a rebased clock", "[replay]") {
    auto src = ReplaySource::fromLog(makeLog(100, 50.0, 0.01));
    REQUIRE(src.ok());
    std::vector<tracker::ImuSample> out;
    (*src)->read(0.0, out);
    REQUIRE(out.size() == 1);
    CHECK(out[0].t_s == Approx(0.0));
    (*src)->read(0.105, out);
    CHECK(out.size() == 11);
    CHECK(out.back().t_s == Approx(0.10));
    CHECK_FALSE((*src)->finished());
    (*src)->read(100.0, out);
    CHECK(out.size() == 100);
    CHECK((*src)->finished());
    CHECK((*src)->stats().samples == 100);
    CHECK((*src)->stats().lost_samples == 0);
    CHECK_FALSE((*src)->live());
    CHECK_THAT((*src)->description(), Catch::Contains("100 samples") && Catch::Contains("100 Hz"));
}

TEST_CASE("replay speed, loop and gaps", "[replay]") {
    ReplayOptions o;
    o.speed = 2.0;
    o.loop = true;
    auto src = ReplaySource::fromLog(makeLog(10, 0.0, 0.1, 4), o);
    REQUIRE(src.ok());
    std::vector<tracker::ImuSample> out;
    (*src)->read(0.48, out);  // 0.96 s of log at speed 2: samples 0..4 (t = 0..0.4) and 5 at t = 0.9
    CHECK(out.size() == 5 + 1);
    CHECK((*src)->stats().lost_samples == 4);
    (*src)->read(10.0, out);
    CHECK_FALSE((*src)->finished());  // looped
    for (std::size_t i = 1; i < out.size(); ++i) CHECK(out[i].t_s > out[i - 1].t_s);
}

TEST_CASE("replay refuses bad options, empty logs and missing files", "[replay]") {
    ReplayOptions bad;
    bad.speed = 0.0;
    CHECK_FALSE(ReplaySource::fromLog(makeLog(3, 0, 0.01), bad).ok());
    CHECK_FALSE(ReplaySource::fromLog(tracker::log::ImuLog{}).ok());
    auto missing = ReplaySource::open("/nonexistent/x.csv");
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().code == ErrorCode::kNotFound);
}
