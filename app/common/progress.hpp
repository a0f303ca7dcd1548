// A progress bar for long work (eval over many files, headless sequences, sim): done/total, rate and time left,
// redrawn in place on stderr at most every 100 ms. Quiet when stderr is not a terminal or when asked to be.
// Times in s (wall clock: this is app code, not tracker code).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

namespace riftlab::app {

struct ProgressOptions {
    bool quiet = false;          // --quiet: never draw
    bool force = false;          // draw even when the stream is not a terminal (tests)
    std::string unit = "items";  // what is counted: "frames", "files", "samples"
    double min_redraw_s = 0.1;   // s, minimum time between redraws
    int bar_width = 24;          // characters of the bar itself
};

// One progress line, e.g. "eval  [#########.........]  37/100 files  12.3 files/s  5s left". Pure, for tests.
// total <= 0 means unknown: no bar and no time left.
std::string formatProgressLine(const std::string& label, std::int64_t done, std::int64_t total, double elapsed_s,
                               const ProgressOptions& options);

// "1h02m", "3m05s", "42s", "0.8s".
std::string formatDuration(double s);

class Progress {
public:
    // Draws on std::cerr; enabled only when stderr is a TTY (isatty) and !options.quiet, or options.force.
    Progress(std::string label, std::int64_t total, ProgressOptions options = {});
    // For tests: a stream and a clock (s) of the caller's choosing.
    Progress(std::string label, std::int64_t total, ProgressOptions options, std::ostream& out,
             std::function<double()> clock_s);
    ~Progress();  // finishes the line when it was drawn
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void set(std::int64_t done);  // absolute count
    void add(std::int64_t n = 1) { set(done_ + n); }
    void setTotal(std::int64_t total) { total_ = total; }
    void setLabel(std::string label) { label_ = std::move(label); }
    // Draws the final state (100 % when done == total) and ends the line. Further calls do nothing.
    void finish();

    bool enabled() const { return enabled_; }
    std::int64_t done() const { return done_; }
    double elapsedS() const;

private:
    void draw();

    std::string label_;
    std::int64_t total_ = 0;
    std::int64_t done_ = 0;
    ProgressOptions options_;
    std::ostream* out_;
    std::function<double()> clock_s_;
    double start_s_ = 0.0;
    double last_draw_s_ = -1e9;
    std::size_t last_width_ = 0;
    bool enabled_ = false;
    bool drawn_ = false;
    bool finished_ = false;
};

// True when stderr is a terminal.
bool stderrIsTerminal();

// `riftlab record`'s progress (issue 28 item 6). Times in s of recording time (the device's clock: wall time for a
// DK1, emulated time for the stepped emulator), sizes in bytes.
struct RecordStatus {
    double elapsed_s = 0.0;
    double total_s = 0.0;      // --seconds
    std::int64_t samples = 0;  // written to the log
    double rate_hz = 0.0;      // samples/s over the last second or so (NaN: not known yet)
    std::int64_t lost = 0;     // lost samples (the device's counter)
    std::uintmax_t bytes = 0;  // the log (and raw file) written so far
};

// "12.3 KiB", "4.50 MiB", "812 B".
std::string formatBytes(std::uintmax_t bytes);
// "record  12.0 s / 60 s  1000 samples/s  12000 samples  lost 0  1.20 MiB" (the status without the hint).
std::string formatRecordStatus(const RecordStatus& s);

inline constexpr const char* kRecordStopHint = "Ctrl-C stops and keeps the data";

// Draws the status: on a terminal redrawn in place (at most every min_redraw_s, with the Ctrl-C hint; finish() draws
// the last state and ends the line), otherwise one plain line every line_period_s of recording time (10 s), so a log
// or a pipe gets a line to read but no carriage returns.
class RecordProgress {
public:
    RecordProgress(std::ostream& out, bool terminal, double line_period_s = 10.0, double min_redraw_s = 0.25);
    ~RecordProgress();  // finish()
    RecordProgress(const RecordProgress&) = delete;
    RecordProgress& operator=(const RecordProgress&) = delete;

    void update(const RecordStatus& s);
    // Ends an in-place line (so what follows starts on a line of its own). Further updates draw nothing.
    void finish();
    long linesWritten() const { return lines_; }

private:
    void draw(const RecordStatus& s);

    std::ostream* out_;
    bool terminal_;
    double line_period_s_;
    double min_redraw_s_;
    double next_line_s_;
    double last_draw_s_ = -1e9;
    std::size_t last_width_ = 0;
    long lines_ = 0;
    bool drawn_ = false;
    bool finished_ = false;
    bool pending_ = false;  // a newer status than the one drawn
    RecordStatus last_;
};

}  // namespace riftlab::app
