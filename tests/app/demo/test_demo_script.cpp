// The demo's --script test hook (parseDemoScript: bad input is a clear error, never a crash) and the newest-sample
// age's p50 / p99 / max over a run (FrameLog: exact in the summary, from the histogram for the UI).
#include <catch2/catch.hpp>
#include <cmath>

#include "app/demo/demo_session.hpp"
#include "app/demo/frame_log.hpp"

using Catch::Matchers::Contains;
using riftlab::app::demo::FrameLog;
using riftlab::app::demo::FrameRow;
using riftlab::app::demo::parseDemoScript;
using riftlab::app::demo::ScriptStep;

TEST_CASE("Demo --script: the steps in order, with their times and actions", "[app][demo][script]") {
    auto steps = parseDemoScript("1.5:pause,2.5:seek=1,3.5:play,4:step,6.5:report,9.5:quit");
    REQUIRE(steps.ok());
    REQUIRE(steps->size() == 6);
    CHECK((*steps)[0].t_s == 1.5);
    CHECK((*steps)[0].action == ScriptStep::Action::kPause);
    CHECK((*steps)[1].action == ScriptStep::Action::kSeek);
    CHECK((*steps)[1].seek_s == 1.0);
    CHECK((*steps)[2].action == ScriptStep::Action::kPlay);
    CHECK((*steps)[3].action == ScriptStep::Action::kStep);
    CHECK((*steps)[4].action == ScriptStep::Action::kReport);
    CHECK((*steps)[5].action == ScriptStep::Action::kQuit);
    CHECK((*steps)[5].text == "9.5:quit");
    auto none = parseDemoScript("");
    REQUIRE(none.ok());
    CHECK(none->empty());
}

TEST_CASE("Demo --script: bad steps are errors that name the step", "[app][demo][script]") {
    for (const char* bad : {"pause", "1:paws", "x:pause", "-1:pause", "nan:pause", "1e9:pause", "1:seek=", "1:seek=-2",
                            "1:seek=inf", "2:pause,1:play", "1:pause,", ",1:pause", "1:pause,,2:play", ":pause"}) {
        INFO(bad);
        auto steps = parseDemoScript(bad);
        REQUIRE_FALSE(steps.ok());
        CHECK_THAT(steps.error().message, Contains("--script: '"));
    }
}

TEST_CASE("The newest-sample age: p50, p99 and max over the run", "[app][demo][age]") {
    FrameLog log;
    CHECK(std::isnan(log.ageSoFar().max_ms));
    for (int i = 1; i <= 200; ++i) {  // 1..200 x 0.1 ms, then one outlier
        FrameRow r;
        r.frame = i;
        r.sample_age_ms = 0.1 * i;
        log.add(r);
    }
    FrameRow late;
    late.sample_age_ms = 250.0;  // beyond the histogram: in its last bin, the max exact
    log.add(late);
    const FrameLog::Summary s = log.summary();
    CHECK(s.sample_age_ms_p50 == Approx(10.1));  // nearest rank: the 101st of 201
    CHECK(s.sample_age_ms_p99 == Approx(19.9));  // the 199th
    CHECK(s.sample_age_ms_max == 250.0);
    const FrameLog::AgeQuantiles a = log.ageSoFar();
    CHECK(a.p50_ms == Approx(10.1).margin(0.011));
    CHECK(a.p99_ms == Approx(19.9).margin(0.011));
    CHECK(a.max_ms == 250.0);
}
