#include "app/common/progress.hpp"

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

// Carriage return, the line, and blanks over whatever a longer previous line (last_width) left behind.
void redrawLine(std::ostream& out, const std::string& line, std::size_t& last_width) {
    out << '\r' << line;
    if (line.size() < last_width) out << std::string(last_width - line.size(), ' ');
    out.flush();
    last_width = line.size();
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
    redrawLine(*out_, formatProgressLine(label_, done_, total_, elapsedS(), options_), last_width_);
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

std::string formatBytes(std::uintmax_t bytes) {
    char buf[32];
    const double b = static_cast<double>(bytes);
    if (bytes < 1024) {
        std::snprintf(buf, sizeof buf, "%ju B", bytes);
    } else if (b < 1024.0 * 1024.0) {
        std::snprintf(buf, sizeof buf, "%.1f KiB", b / 1024.0);
    } else if (b < 1024.0 * 1024.0 * 1024.0) {
        std::snprintf(buf, sizeof buf, "%.2f MiB", b / (1024.0 * 1024.0));
    } else {
        std::snprintf(buf, sizeof buf, "%.2f GiB", b / (1024.0 * 1024.0 * 1024.0));
    }
    return buf;
}

std::string formatRecordStatus(const RecordStatus& s) {
    char buf[256];
    char rate[32] = "-";
    if (std::isfinite(s.rate_hz)) std::snprintf(rate, sizeof rate, "%.0f", s.rate_hz);
    std::snprintf(buf, sizeof buf, "record  %.1f s / %.0f s  %s samples/s  %lld samples  lost %lld  %s", s.elapsed_s,
                  s.total_s, rate, static_cast<long long>(s.samples), static_cast<long long>(s.lost),
                  formatBytes(s.bytes).c_str());
    return buf;
}

RecordProgress::RecordProgress(std::ostream& out, bool terminal, double line_period_s, double min_redraw_s)
    : out_(&out),
      terminal_(terminal),
      line_period_s_(line_period_s > 0.0 ? line_period_s : 10.0),
      min_redraw_s_(min_redraw_s),
      next_line_s_(line_period_s_) {}

RecordProgress::~RecordProgress() { finish(); }

void RecordProgress::update(const RecordStatus& s) {
    if (finished_ || !std::isfinite(s.elapsed_s)) return;
    if (terminal_) {
        last_ = s;
        if (s.elapsed_s - last_draw_s_ + 1e-9 < min_redraw_s_) {
            pending_ = true;
            return;
        }
        draw(s);
        return;
    }
    if (s.elapsed_s + 1e-9 < next_line_s_) return;
    while (next_line_s_ <= s.elapsed_s + 1e-9) next_line_s_ += line_period_s_;
    *out_ << formatRecordStatus(s) << '\n';
    out_->flush();
    ++lines_;
}

void RecordProgress::draw(const RecordStatus& s) {
    last_draw_s_ = s.elapsed_s;
    pending_ = false;
    redrawLine(*out_, formatRecordStatus(s) + "  (" + kRecordStopHint + ")", last_width_);
    drawn_ = true;
}

void RecordProgress::finish() {
    if (finished_) return;
    finished_ = true;
    if (terminal_ && pending_) draw(last_);  // the last state, not one up to min_redraw_s old
    if (terminal_ && drawn_) {
        *out_ << '\n';
        out_->flush();
    }
}

}  // namespace riftlab::app
