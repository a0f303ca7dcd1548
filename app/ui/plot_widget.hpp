// A time plot with a y axis (tick labels in the series' unit), one or more lines, each with its mean as a dashed
// horizontal line and a legend entry ("name  mean 0.123 deg"). Draws with ImGui's window draw list; the data are
// PlotSeries (app/ui/plot_series.hpp), resampled over their window. Call between ImGui::Begin and ImGui::End.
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
    double lo = std::numeric_limits<double>::quiet_NaN();  // y range; NaN: from the data (0 included)
    double hi = std::numeric_limits<double>::quiet_NaN();
    double reference = std::numeric_limits<double>::quiet_NaN();  // a solid red line (a bound), NaN: none
};

// Evenly spaced ticks at 1, 2 or 5 times a power of ten covering [lo, hi] (at most about max_ticks).
std::vector<double> niceTicks(double lo, double hi, int max_ticks = 5);

// The plot, full width, height_px tall (legend below it).
void drawPlot(const char* id, const std::vector<PlotLine>& lines, const PlotAxis& axis, float height_px);

}  // namespace riftlab::app::ui
