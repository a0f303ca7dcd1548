// The live plots' axes (app/ui/plot_widget.hpp) and the per-sample reference of a series (plot_series.hpp): every
// linear axis has at least two labelled ticks at its ends, covering the data; the log axis spans the decades of the
// data so a predictor 100x worse than the others leaves theirs readable; the bound kept per sample is the one of
// that sample, not the newest (issue 28 item 5).
#include <catch2/catch.hpp>
#include <cmath>

#include "app/ui/plot_series.hpp"
#include "app/ui/plot_widget.hpp"

using namespace riftlab::app::ui;

namespace {
void checkTicks(const std::vector<double>& got, const std::vector<double>& want) {
    REQUIRE(got.size() == want.size());
    for (std::size_t i = 0; i < got.size(); ++i) CHECK(got[i] == Approx(want[i]));
}
}  // namespace

TEST_CASE("linear axis: at least two ticks, the range widened to them, 1-2-5 steps", "[app][ui][plot]") {
    // 0 to 4.4 once gave one tick only (0): the 5 step was past the top.
    AxisScale a = linearAxis(0.0, 4.4, 2);
    REQUIRE(a.ticks.size() >= 2);
    CHECK(a.ticks.front() == Approx(0.0));
    CHECK(a.hi >= 4.4);
    CHECK(a.ticks.back() == Approx(a.hi));
    a = linearAxis(0.0, 4.4, 5);
    checkTicks(a.ticks, {0.0, 2.0, 4.0, 6.0});  // step 1 would need 6 ticks (0 to 5)
    for (int max_ticks : {2, 3, 4, 5, 8}) {
        for (double hi : {1e-4, 0.0123, 0.9, 1.0, 1.7, 2.2, 4.4, 9.99, 17.0, 63.0, 999.0, 1234.0, 86400.0}) {
            for (double lo : {0.0, -0.3 * hi, 0.5 * hi}) {
                const AxisScale s = linearAxis(lo, hi, max_ticks);
                INFO("lo " << lo << " hi " << hi << " max_ticks " << max_ticks);
                REQUIRE(s.ticks.size() >= 2);
                CHECK(static_cast<int>(s.ticks.size()) <= (lo < 0.0 ? std::max(max_ticks, 3) : max_ticks));
                CHECK(s.lo <= lo + 1e-12);
                CHECK(s.hi >= hi - 1e-12);
                CHECK(s.ticks.front() == Approx(s.lo));
                CHECK(s.ticks.back() == Approx(s.hi));
                const double step = s.ticks[1] - s.ticks[0];
                const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
                CHECK((m == Approx(1.0) || m == Approx(2.0) || m == Approx(5.0)));
                CHECK(s.fraction(lo) >= -1e-9);
                CHECK(s.fraction(hi) <= 1.0 + 1e-9);
            }
        }
    }
    // Degenerate input: a usable axis, never NaN.
    for (auto [lo, hi] :
         {std::pair{0.0, 0.0}, std::pair{3.0, 3.0}, std::pair{std::nan(""), std::nan("")}, std::pair{2.0, 1.0}}) {
        const AxisScale s = linearAxis(lo, hi);
        CHECK(s.ticks.size() >= 2);
        CHECK(std::isfinite(s.lo));
        CHECK(s.hi > s.lo);
    }
}

TEST_CASE("log axis: decades of the data, 2 and 5 within one decade, every predictor readable", "[app][ui][plot]") {
    AxisScale a = logAxis(0.02, 3.1);  // the others near 0.02-0.2 deg, none at 3 deg
    CHECK(a.lo == Approx(0.01));
    CHECK(a.hi == Approx(10.0));
    checkTicks(a.ticks, {0.01, 0.1, 1.0, 10.0});
    // A 0.03 deg error and a 0.06 deg one are 0.1 of the height apart, not 1 % as on a linear 0-3 deg axis.
    CHECK(a.fraction(0.06) - a.fraction(0.03) == Approx(std::log10(2.0) / 3.0));
    a = logAxis(0.03, 0.08);
    CHECK(a.ticks.size() == 4);  // 0.01, 0.02, 0.05, 0.1
    CHECK(a.ticks[1] == Approx(0.02));
    CHECK(a.ticks[2] == Approx(0.05));
    a = logAxis(1e-9, 50.0, 4);  // at most 4 decades: the bottom raised
    CHECK(a.lo == Approx(0.01));
    CHECK(a.hi == Approx(100.0));
    CHECK(a.fraction(0.0) == 0.0);
    CHECK(a.fraction(-1.0) == 0.0);
    const AxisScale d = logAxis(std::nan(""), 0.0);  // nothing positive yet
    CHECK(d.ticks.size() >= 2);
    CHECK(d.hi > d.lo);
}

TEST_CASE("tick labels carry the unit", "[app][ui][plot]") {
    CHECK(formatTick(0.05, "deg") == "0.05 deg");
    CHECK(formatTick(20.0, "ms") == "20 ms");
    CHECK(formatTick(1500.0, "Hz") == "1500 Hz");
    CHECK(formatTick(-1e-15, "deg/s") == "0 deg/s");
    CHECK(formatTick(-2.5, "s") == "-2.5 s");
    CHECK(formatTick(3.0, "") == "3");
}

TEST_CASE("a series keeps each sample's reference (the bound as it was then)", "[app][ui][plot]") {
    PlotSeries s("display correction", "deg/s", 2.0);
    CHECK_FALSE(s.hasReference());
    CHECK(s.resampledReference(8).empty());
    for (int i = 0; i <= 20; ++i) {
        const double t = 0.1 * i;
        s.add(t, 0.1, t < 1.0 ? 0.5 : 3.0);  // a still head (0.5 deg/s), then a turn (3 deg/s)
    }
    REQUIRE(s.hasReference());
    CHECK(s.maxReference() == Approx(3.0));
    const std::vector<float> r = s.resampledReference(21);
    REQUIRE(r.size() == 21);
    CHECK(r.front() == Approx(0.5f));  // the old samples keep their own bound, not the newest 3.0
    CHECK(r.back() == Approx(3.0f));
    // Old points leave the window with their references.
    for (int i = 21; i <= 60; ++i) s.add(0.1 * i, 0.1);
    CHECK_FALSE(s.hasReference());
    CHECK(std::isnan(s.maxReference()));
    CHECK(s.minPositive() == Approx(0.1));
    s.add(6.1, 0.2, std::nan(""));
    CHECK_FALSE(s.hasReference());
    s.clear();
    CHECK(std::isnan(s.minPositive()));
}
