// Progress bar: the line's bar, counts, rate and time left; quiet unless forced (tests have no TTY); redraw limit.
#include <catch2/catch.hpp>

#include <sstream>

#include "app/progress.hpp"

using namespace riftlab::app;
using Catch::Matchers::Contains;

TEST_CASE("progress line shows bar, count, rate and time left", "[app][progress]") {
    ProgressOptions o;
    o.unit = "frames";
    o.bar_width = 10;
    const std::string line = formatProgressLine("demo", 30, 120, 2.0, o);
    CHECK_THAT(line, Contains("[##........]"));
    CHECK_THAT(line, Contains("25%"));
    CHECK_THAT(line, Contains("30/120 frames"));
    CHECK_THAT(line, Contains("15.0 frames/s"));
    CHECK_THAT(line, Contains("6.0s left"));  // 90 frames at 15 frames/s
    const std::string unknown = formatProgressLine("sim", 500, 0, 1.0, o);
    CHECK_THAT(unknown, Contains("500 frames"));
    CHECK_THAT(unknown, !Contains("left"));
    CHECK_THAT(formatProgressLine("x", 120, 120, 4.0, o), Contains("100%"));
}

TEST_CASE("durations", "[app][progress]") {
    CHECK(formatDuration(0.84) == "0.8s");
    CHECK(formatDuration(42.0) == "42s");
    CHECK(formatDuration(185.0) == "3m05s");
    CHECK(formatDuration(3720.0) == "1h02m");
}

TEST_CASE("progress draws in place when forced, throttled, and stays quiet otherwise", "[app][progress]") {
    double now = 0.0;
    std::ostringstream out;
    {
        ProgressOptions o;
        o.force = true;
        Progress p("eval", 100, o, out, [&] { return now; });
        REQUIRE(p.enabled());
        for (int i = 1; i <= 100; ++i) {
            now += 0.01;  // 10 ms per item: a redraw every 10 items at most
            p.set(i);
        }
    }
    const std::string s = out.str();
    const auto redraws = std::count(s.begin(), s.end(), '\r');
    CHECK(redraws >= 9);
    CHECK(redraws <= 12);
    CHECK_THAT(s, Contains("100/100"));
    CHECK(s.back() == '\n');

    std::ostringstream quiet_out;
    {
        ProgressOptions o;
        o.force = true;
        o.quiet = true;
        Progress p("eval", 10, o, quiet_out, [&] { return now; });
        CHECK_FALSE(p.enabled());
        p.set(10);
    }
    CHECK(quiet_out.str().empty());
    // The real constructor: the test's stderr is not a terminal under ctest.
    if (!stderrIsTerminal()) CHECK_FALSE(Progress("x", 1).enabled());
}
