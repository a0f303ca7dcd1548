// A time plot with a y axis (tick labels in the series' unit, at least two of them), one or more lines, each with its
// mean as a dashed horizontal line and a legend entry ("name  mean 0.123 deg"), optionally a log y axis (lines whose
// values span decades, e.g. the `none` predictor's error beside the others'), a series' per-sample reference (a
// bound as it was at each sample) drawn as a red line, and time labels under the plot ("-5 s" ... "0 s"). Draws
// with ImGui's window draw list; the data are PlotSeries (app/ui/plot_series.hpp), resampled over their window. Call
// between ImGui::Begin and ImGui::End. The axis arithmetic (linearAxis, logAxis, formatTick) is pure, for tests.
#pragma once

#include <imgui.h>

#include <limits>
#include <string>
#include <vector>

#include "app/ui/plot_series.hpp"

namespace riftlab::app::ui {

struct PlotLine {
    const PlotSeries* series = nullptr;
    ImU32 color = IM_COL32(230, 230, 230, 255);
    std::string legend;  // name for the legend ("": the entry says only the mean, none without a mean)
    double mean = std::numeric_limits<double>::quiet_NaN();  // the dashed line and the legend's figure (NaN: none)
    float thickness = 1.0f;
};

struct PlotAxis {
    std::string title;                                     // drawn at the top left inside the plot
    std::string unit;                                      // of the tick labels and legend ("deg")
    double lo = std::numeric_limits<double>::quiet_NaN();  // y range; NaN: from the data (0 included when linear)
    double hi = std::numeric_limits<double>::quiet_NaN();
    double reference = std::numeric_limits<double>::quiet_NaN();  // a constant solid red line, NaN: none
    bool log_scale = false;                                       // log10 y axis (values <= 0 at the bottom)
    bool time_labels = false;  // the time axis's labels under the plot, s before the newest point
};

// An axis range and its labelled ticks: lo and hi are ticks themselves (the range is widened to them).
struct AxisScale {
    double lo = 0.0;
    double hi = 1.0;
    bool log = false;
    std::vector<double> ticks;  // ascending, lo first and hi last
    // 0 at lo, 1 at hi (log: in log10); values outside give < 0 or > 1, non-positive ones on a log axis -> 0.
    double fraction(double v) const;
};

// [lo, hi] widened to multiples of a step of 1, 2 or 5 x 10^n, the smallest step that gives at most max_ticks
// ticks (at least 2: lo and hi; 3 when the range crosses zero). A degenerate or non-finite range gives [lo, lo + 1]
// (or [0, 1]).
AxisScale linearAxis(double lo, double hi, int max_ticks = 5);
// Log10 from the decade at or below lo to the decade at or above hi, at most max_decades (the bottom is raised),
// ticks at each decade and, when it spans one decade, at 2 and 5 x between. lo <= 0 or non-finite: one decade below
// hi.
AxisScale logAxis(double lo, double hi, int max_decades = 4);
// "0.05 deg", "20 ms", "1500 Hz", "0 samples" (3 significant digits, no exponent below 10^6): tick labels, the
// legend's means and the plot titles' current values.
std::string formatTick(double v, const std::string& unit);

// Evenly spaced ticks at 1, 2 or 5 times a power of ten covering [lo, hi] (at most about max_ticks).
std::vector<double> niceTicks(double lo, double hi, int max_ticks = 5);

// The plot, full width, height_px tall (time labels and legend below it).
void drawPlot(const char* id, const std::vector<PlotLine>& lines, const PlotAxis& axis, float height_px);

}  // namespace riftlab::app::ui
