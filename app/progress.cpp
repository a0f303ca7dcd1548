#include "app/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace riftlab::app {

namespace {

double steadyNowS() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string rateText(double rate) {
    char buf[32];
    if (rate >= 100.0) {
        std::snprintf(buf, sizeof buf, "%.0f", rate);
    } else if (rate >= 10.0) {
        std::snprintf(buf, sizeof buf, "%.1f", rate);
    } else {
        std::snprintf(buf, sizeof buf, "%.2f", rate);
    }
    return buf;
}

}  // namespace

bool stderrIsTerminal() { return ::isatty(::fileno(stderr)) == 1; }

std::string formatDuration(double s) {
    if (!std::isfinite(s) || s < 0.0) return "?";
    char buf[32];
    if (s < 10.0) {
        std::snprintf(buf, sizeof buf, "%.1fs", s);
    } else if (s < 60.0) {
        std::snprintf(buf, sizeof buf, "%.0fs", s);
    } else if (s < 3600.0) {
        const long t = std::lround(s);
        std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
    } else {
        const long t = std::lround(s / 60.0);
        std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 60, t % 60);
    }
    return buf;
}

std::string formatProgressLine(const std::string& label, std::int64_t done, std::int64_t total, double elapsed_s,
                               const ProgressOptions& options) {
    std::ostringstream os;
    os << label;
    if (total > 0) {
        const double frac = std::clamp(static_cast<double>(done) / static_cast<double>(total), 0.0, 1.0);
        const int width = std::max(1, options.bar_width);
        const int filled = static_cast<int>(std::floor(frac * width + 1e-9));
        os << "  [" << std::string(static_cast<std::size_t>(filled), '#')
           << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << static_cast<int>(frac * 100.0)
           << "%  " << done << "/" << total << " " << options.unit;
    } else {
        os << "  " << done << " " << options.unit;
    }
    if (elapsed_s > 0.0 && done > 0) {
        const double rate = static_cast<double>(done) / elapsed_s;
        os << "  " << rateText(rate) << " " << options.unit << "/s";
        if (total > 0 && done < total) {
            os << "  " << formatDuration(static_cast<double>(total - done) / rate) << " left";
        } else {
            os << "  " << formatDuration(elapsed_s) << " total";
        }
    }
    return os.str();
}

Progress::Progress(std::string label, std::int64_t total, ProgressOptions options)
    : Progress(std::move(label), total, options, std::cerr, steadyNowS) {
    enabled_ = !options_.quiet && (options_.force || stderrIsTerminal());
}

Progress::Progress(std::string label, std::int64_t total, ProgressOptions options, std::ostream& out,
                   std::function<double()> clock_s)
    : label_(std::move(label)),
      total_(total),
      options_(std::move(options)),
      out_(&out),
      clock_s_(std::move(clock_s)),
      start_s_(clock_s_()),
      enabled_(!options_.quiet && options_.force) {}

Progress::~Progress() { finish(); }

double Progress::elapsedS() const { return clock_s_() - start_s_; }

void Progress::set(std::int64_t done) {
    done_ = done;
    if (!enabled_ || finished_) return;
    const double now = clock_s_();
    if (now - last_draw_s_ < options_.min_redraw_s && !(total_ > 0 && done_ >= total_)) return;
    last_draw_s_ = now;
    draw();
}

void Progress::draw() {
    const std::string line = formatProgressLine(label_, done_, total_, elapsedS(), options_);
    // Carriage return, the line, and blanks over whatever a longer previous line left behind.
    *out_ << '\r' << line;
    if (line.size() < last_width_) *out_ << std::string(last_width_ - line.size(), ' ');
    out_->flush();
    last_width_ = line.size();
    drawn_ = true;
}

void Progress::finish() {
    if (finished_) return;
    if (enabled_) {
        draw();
        *out_ << '\n';
        out_->flush();
    }
    finished_ = true;
}

}  // namespace riftlab::app
