// A small PNG line-plot writer (axes, ticks, tick labels, axis labels, title, legend) for the paper's figures
// (Fig. 9 prediction error, Fig. 11 position error). Text with stb_easy_font, PNG with stb_image_write (libstb-dev).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace riftlab::app::plot {

struct Series {
    std::string label;
    std::vector<double> x, y;  // same length; non-finite points break the line
    std::array<std::uint8_t, 3> rgb{0, 0, 0};
};

struct PlotOptions {
    std::string title;
    std::string x_label;
    std::string y_label;
    int width_px = 960;
    int height_px = 540;
    bool log_y = false;  // logarithmic y axis (decades); non-positive values are left out
    double y_min = 0.0;  // with y_min < y_max, a fixed y range; otherwise from the data (linear axes start at 0)
    double y_max = 0.0;
    bool legend_bottom = false;  // legend at the bottom right instead of the top right
};

// Standard colours for up to four series (blue, orange, green, red).
std::array<std::uint8_t, 3> seriesColour(int i);

// Draws the series and writes a PNG. kInvalidArgument for no data or a bad size, kIo when the file cannot be written.
Expected<void> writeLinePlot(const std::string& path, const std::vector<Series>& series, const PlotOptions& options);

// Several plots, each with its own series and options (the same width_px), stacked top to bottom in one PNG
// (through AtomicFile, as writeLinePlot). Errors as writeLinePlot's.
struct Panel {
    std::vector<Series> series;
    PlotOptions options;
};
Expected<void> writeStackedLinePlots(const std::string& path, const std::vector<Panel>& panels);

// An 8-bit RGB image (rows top first) as PNG through AtomicFile (app/common/atomic_file.hpp): the target is replaced
// only by a complete file; kIo naming the path and the reason (e.g. no space left) otherwise.
Expected<void> writePngFile(const std::string& path, int width, int height, const std::uint8_t* rgb);
// The same for riftlab's own frame_NNNN.png in an output folder: through replaceFileName (a link at `path` is
// replaced, never written through).
Expected<void> writeFramePng(const std::string& path, int width, int height, const std::uint8_t* rgb);

}  // namespace riftlab::app::plot
