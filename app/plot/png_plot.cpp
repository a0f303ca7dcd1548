#include "app/plot/png_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "app/common/atomic_file.hpp"

#define STB_IMAGE_WRITE_STATIC  // private copy: no clash with other users of stb_image_write
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wshadow"
#include <stb/stb_easy_font.h>
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

namespace riftlab::app::plot {

namespace {

using Rgb = std::array<std::uint8_t, 3>;

class Canvas {
public:
    Canvas(int w, int h) : w_(w), h_(h), px_(static_cast<std::size_t>(w) * h * 3, 255) {}
    void set(int x, int y, const Rgb& c) {
        if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
        std::uint8_t* p = &px_[(static_cast<std::size_t>(y) * w_ + x) * 3];
        p[0] = c[0];
        p[1] = c[1];
        p[2] = c[2];
    }
    void rect(int x0, int y0, int x1, int y1, const Rgb& c) {
        for (int y = std::max(0, y0); y < std::min(h_, y1); ++y)
            for (int x = std::max(0, x0); x < std::min(w_, x1); ++x) set(x, y, c);
    }
    // Line of the given thickness (a disc stamped along a DDA walk).
    void line(double x0, double y0, double x1, double y1, const Rgb& c, int thick) {
        const double n = std::max({std::abs(x1 - x0), std::abs(y1 - y0), 1.0});
        const int r = thick / 2;
        for (int i = 0; i <= static_cast<int>(n); ++i) {
            const double u = i / n;
            const int x = static_cast<int>(std::lround(x0 + (x1 - x0) * u));
            const int y = static_cast<int>(std::lround(y0 + (y1 - y0) * u));
            rect(x - r, y - r, x - r + thick, y - r + thick, c);
        }
    }
    // Text with its top-left corner at (x, y), scaled by s (stb_easy_font glyphs are about 7 px high).
    void text(double x, double y, const std::string& s, const Rgb& c, int scale) {
        static char vbuf[60000];
        std::string copy = s;
        const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, vbuf, sizeof(vbuf));
        for (int q = 0; q < quads; ++q) {
            const float* v = reinterpret_cast<const float*>(vbuf + q * 64);  // 4 vertices of 16 bytes
            const float qx0 = v[0], qy0 = v[1], qx1 = v[8], qy1 = v[9];
            rect(static_cast<int>(x + qx0 * scale), static_cast<int>(y + qy0 * scale),
                 static_cast<int>(x + qx1 * scale), static_cast<int>(y + qy1 * scale), c);
        }
    }
    static int textWidth(const std::string& s, int scale) {
        std::string copy = s;
        return stb_easy_font_width(copy.data()) * scale;
    }
    Expected<void> writePng(const std::string& path) const { return writePngFile(path, w_, h_, px_.data()); }
    int width() const { return w_; }
    const std::vector<std::uint8_t>& pixels() const { return px_; }

private:
    int w_, h_;
    std::vector<std::uint8_t> px_;
};

// "Nice" tick step (1, 2 or 5 times a power of ten) for about `count` ticks over span.
double niceStep(double span, int count) {
    const double raw = span / std::max(1, count);
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / p;
    return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * p;
}

std::string fmt(double v, double step) {
    char b[64];
    const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    std::snprintf(b, sizeof b, "%.*f", std::clamp(decimals, 0, 6), std::abs(v) < 1e-12 * step ? 0.0 : v);
    return b;
}

}  // namespace

std::array<std::uint8_t, 3> seriesColour(int i) {
    static const Rgb k[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40}, {148, 103, 189}};
    return k[static_cast<std::size_t>(i) % 5];
}

namespace {

// The plot drawn on a canvas of the options' size; `path` only names the plot in errors.
Expected<Canvas> drawLinePlot(const std::string& path, const std::vector<Series>& series, const PlotOptions& o) {
    if (o.width_px < 200 || o.height_px < 150 || o.width_px > 8000 || o.height_px > 8000) {
        return makeError(ErrorCode::kInvalidArgument, "plot size must be 200x150 to 8000x8000 px");
    }
    double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
    for (const Series& s : series) {
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (o.log_y && s.y[i] <= 0)) continue;
            xmin = std::min(xmin, s.x[i]);
            xmax = std::max(xmax, s.x[i]);
            ymin = std::min(ymin, s.y[i]);
            ymax = std::max(ymax, s.y[i]);
        }
    }
    if (!(xmax >= xmin) || !(ymax >= ymin)) return makeError(ErrorCode::kInvalidArgument, "nothing to plot: " + path);
    if (xmax == xmin) xmax = xmin + 1.0;
    if (o.y_min < o.y_max) {
        ymin = o.y_min;
        ymax = o.y_max;
    } else if (o.log_y) {
        ymin = std::pow(10.0, std::floor(std::log10(ymin)));
        ymax = std::pow(10.0, std::ceil(std::log10(ymax)));
        if (ymax <= ymin) ymax = ymin * 10;
    } else {
        ymin = std::min(0.0, ymin);
        ymax = ymax <= ymin ? ymin + 1.0 : ymax * 1.05;
    }

    Canvas c(o.width_px, o.height_px);
    const Rgb black{0, 0, 0}, grid{225, 225, 225}, grey{90, 90, 90};
    const int left = 90, right = 30, top = 64, bottom = 70;
    const int pw = o.width_px - left - right, ph = o.height_px - top - bottom;
    auto X = [&](double x) { return left + (x - xmin) / (xmax - xmin) * pw; };
    auto Y = [&](double y) {
        const double u = o.log_y ? (std::log10(y) - std::log10(ymin)) / (std::log10(ymax) - std::log10(ymin))
                                 : (y - ymin) / (ymax - ymin);
        return top + (1.0 - u) * ph;
    };

    // Grid and ticks.
    const double xs = niceStep(xmax - xmin, 8);
    for (double x = std::ceil(xmin / xs) * xs; x <= xmax + 1e-9 * xs; x += xs) {
        const int px = static_cast<int>(std::lround(X(x)));
        c.rect(px, top, px + 1, top + ph, grid);
        c.rect(px, top + ph, px + 1, top + ph + 6, black);
        const std::string t = fmt(x, xs);
        c.text(px - Canvas::textWidth(t, 2) / 2.0, top + ph + 10, t, black, 2);
    }
    std::vector<double> yt;
    double ys = 1.0;
    if (o.log_y) {
        for (double y = ymin; y <= ymax * 1.0001; y *= 10.0) yt.push_back(y);
    } else {
        ys = niceStep(ymax - ymin, 6);
        for (double y = std::ceil(ymin / ys) * ys; y <= ymax + 1e-9 * ys; y += ys) yt.push_back(y);
    }
    for (double y : yt) {
        const int py = static_cast<int>(std::lround(Y(y)));
        c.rect(left, py, left + pw, py + 1, grid);
        c.rect(left - 6, py, left, py + 1, black);
        char b[64];
        if (o.log_y) std::snprintf(b, sizeof b, "%g", y);
        const std::string t = o.log_y ? std::string(b) : fmt(y, ys);
        c.text(left - 10 - Canvas::textWidth(t, 2), py - 7, t, black, 2);
    }
    // Axes box.
    c.rect(left, top, left + pw, top + 2, black);
    c.rect(left, top + ph - 1, left + pw, top + ph + 1, black);
    c.rect(left - 1, top, left + 1, top + ph, black);
    c.rect(left + pw - 1, top, left + pw + 1, top + ph, black);

    // Data, clipped to the plot area.
    for (const Series& s : series) {
        bool have = false;
        double px0 = 0, py0 = 0;
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
            const bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (!o.log_y || s.y[i] > 0);
            if (!ok) {
                have = false;
                continue;
            }
            const double px = X(s.x[i]);
            const double py = std::clamp(Y(s.y[i]), static_cast<double>(top), static_cast<double>(top + ph));
            if (have) c.line(px0, py0, px, py, s.rgb, 2);
            px0 = px;
            py0 = py;
            have = true;
        }
    }

    // Title, axis labels (y label above the axis, horizontal), legend at the top right inside the plot.
    const int title_scale = Canvas::textWidth(o.title, 3) > o.width_px - 20 ? 2 : 3;  // long titles: smaller
    c.text((o.width_px - Canvas::textWidth(o.title, title_scale)) / 2.0, 8, o.title, black, title_scale);
    c.text(left + (pw - Canvas::textWidth(o.x_label, 2)) / 2.0, top + ph + 38, o.x_label, grey, 2);
    c.text(10, top - 22, o.y_label, grey, 2);
    int lw = 0;
    for (const Series& s : series) lw = std::max(lw, Canvas::textWidth(s.label, 2));
    const int lx = left + pw - lw - 60;
    const int ly = o.legend_bottom ? top + ph - 22 * static_cast<int>(series.size()) - 10 : top + 12;
    c.rect(lx - 8, ly - 8, left + pw - 10, ly + 22 * static_cast<int>(series.size()) + 2, {250, 250, 250});
    for (std::size_t k = 0; k < series.size(); ++k) {
        const int y = ly + 22 * static_cast<int>(k);
        c.rect(lx, y + 6, lx + 30, y + 10, series[k].rgb);
        c.text(lx + 38, y, series[k].label, black, 2);
    }
    return c;
}

}  // namespace

Expected<void> writeLinePlot(const std::string& path, const std::vector<Series>& series, const PlotOptions& o) {
    auto c = drawLinePlot(path, series, o);
    if (!c) return c.error();
    return c->writePng(path);
}

Expected<void> writeStackedLinePlots(const std::string& path, const std::vector<Panel>& panels) {
    if (panels.empty()) return makeError(ErrorCode::kInvalidArgument, "nothing to plot: " + path);
    std::vector<std::uint8_t> rgb;
    int width = 0, height = 0;
    for (const Panel& p : panels) {
        auto c = drawLinePlot(path, p.series, p.options);
        if (!c) return c.error();
        if (width != 0 && c->width() != width) {
            return makeError(ErrorCode::kInvalidArgument, path + ": stacked plots must have the same width");
        }
        width = c->width();
        height += p.options.height_px;
        rgb.insert(rgb.end(), c->pixels().begin(), c->pixels().end());
    }
    return writePngFile(path, width, height, rgb.data());
}

namespace {

Expected<std::string> encodePng(const std::string& path, int width, int height, const std::uint8_t* rgb) {
    if (width <= 0 || height <= 0 || rgb == nullptr) {
        return makeError(ErrorCode::kInvalidArgument, path + ": image to write is empty");
    }
    std::string png;
    const auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
    };
    if (stbi_write_png_to_func(append, &png, width, height, 3, rgb, width * 3) == 0 || png.empty()) {
        return makeError(ErrorCode::kInternal, path + ": PNG encoding failed");
    }
    return png;
}

}  // namespace

Expected<void> writePngFile(const std::string& path, int width, int height, const std::uint8_t* rgb) {
    Expected<std::string> png = encodePng(path, width, height, rgb);
    if (!png) return png.error();
    return writeFileAtomic(path, *png);
}

Expected<void> writeFramePng(const std::string& path, int width, int height, const std::uint8_t* rgb) {
    Expected<std::string> png = encodePng(path, width, height, rgb);
    if (!png) return png.error();
    return replaceFileName(path, *png);
}

}  // namespace riftlab::app::plot
