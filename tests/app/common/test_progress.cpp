// Progress bar: the line's bar, counts, rate and time left; quiet unless forced (tests have no TTY); redraw limit.
#include <algorithm>
#include <catch2/catch.hpp>
#include <limits>
#include <sstream>

#include "app/common/progress.hpp"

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

TEST_CASE("record's status line: elapsed, rate, samples, lost, size", "[progress][record]") {
    using riftlab::app::formatBytes;
    using riftlab::app::formatRecordStatus;
    CHECK(formatBytes(812) == "812 B");
    CHECK(formatBytes(12 * 1024 + 300) == "12.3 KiB");
    CHECK(formatBytes(std::uintmax_t(4718592)) == "4.50 MiB");
    riftlab::app::RecordStatus s;
    s.elapsed_s = 12.04;
    s.total_s = 60.0;
    s.samples = 12000;
    s.rate_hz = 999.6;
    s.lost = 3;
    s.bytes = 1258291;
    CHECK(formatRecordStatus(s) == "record  12.0 s / 60 s  1000 samples/s  12000 samples  lost 3  1.20 MiB");
    s.rate_hz = std::numeric_limits<double>::quiet_NaN();
    CHECK_THAT(formatRecordStatus(s), Catch::Contains("  - samples/s"));
}

TEST_CASE("record's progress: in place on a terminal, a plain line every 10 s otherwise", "[progress][record]") {
    riftlab::app::RecordStatus s;
    s.total_s = 25.0;
    s.rate_hz = 1000.0;
    {
        std::ostringstream out;
        riftlab::app::RecordProgress p(out, /*terminal=*/false);
        for (int k = 1; k <= 500; ++k) {  // 25 s in 50 ms steps
            s.elapsed_s = k * 0.05;
            s.samples = k * 50;
            p.update(s);
        }
        p.finish();
        const std::string text = out.str();
        CHECK(p.linesWritten() == 2);
        CHECK(text.find('\r') == std::string::npos);
        CHECK_THAT(text, Catch::StartsWith("record  10.0 s / 25 s  1000 samples/s  10000 samples  lost 0"));
        CHECK_THAT(text, Catch::Contains("\nrecord  20.0 s / 25 s"));
        CHECK(std::count(text.begin(), text.end(), '\n') == 2);
    }
    {
        std::ostringstream out;
        riftlab::app::RecordProgress p(out, /*terminal=*/true);
        for (int k = 1; k <= 40; ++k) {  // 2 s: redrawn every 0.25 s
            s.elapsed_s = k * 0.05;
            p.update(s);
        }
        p.finish();
        const std::string text = out.str();
        CHECK(std::count(text.begin(), text.end(), '\r') == 9);  // 0.05, 0.30, ..., 1.80 s and the last state
        CHECK(std::count(text.begin(), text.end(), '\n') == 1);  // the line ended once, by finish()
        CHECK_THAT(text, Catch::Contains("(Ctrl-C stops and keeps the data)") && Catch::EndsWith("\n"));
        CHECK_THAT(text, Catch::Contains("record  2.0 s / 25 s"));
    }
}
