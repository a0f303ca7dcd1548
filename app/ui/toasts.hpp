// Toasts: short messages near the top of the (desktop) window for every action's result and every error. Each
// toast is shown for a few seconds, then fades out; several stack downwards, newest on top; errors have their own
// colour and last longer. The model (push, expire by time) is pure; draw() builds one ImGui window per frame.
//
// How to wire (the demo loop):
//   ui::Toasts toasts;                                   // one per desktop window (TuningUi owns one: toasts())
//   toasts.info("saved " + path, now_s);                 // an action's result
//   toasts.error(err.message, now_s);                    // any error
//   ... per frame, between ImGui::NewFrame() and ImGui::Render():
//   toasts.draw(now_s, display_w_px);                    // (TuningUi::draw does this for its own toasts)
// Times are the caller's clock in s (any monotonic clock; the loop's now_s).
#pragma once

#include <cstddef>
#include <deque>
#include <string>

namespace riftlab::app::ui {

enum class ToastKind { kInfo, kError };

struct Toast {
    std::string text;
    ToastKind kind = ToastKind::kInfo;
    double start_s = 0.0;  // s, when it was pushed
    double life_s = 0.0;   // s, shown in full for life_s - fade_s, then fading for fade_s
    int repeats = 1;       // the same text pushed again while shown: counted, not stacked
};

struct ToastTiming {
    double info_s = 4.0;        // s, an action's result
    double error_s = 10.0;      // s, an error (long enough to read a path)
    double fade_s = 1.0;        // s, the fade at the end of the life
    std::size_t max_shown = 6;  // the oldest go first beyond this
};

class Toasts {
public:
    explicit Toasts(ToastTiming timing = {}) : timing_(timing) {}

    void info(std::string text, double now_s) { push(std::move(text), ToastKind::kInfo, now_s); }
    void error(std::string text, double now_s) { push(std::move(text), ToastKind::kError, now_s); }
    void push(std::string text, ToastKind kind, double now_s);

    // Drops the toasts whose life is over at now_s (draw() calls it).
    void expire(double now_s);
    // Newest first.
    const std::deque<Toast>& shown() const { return toasts_; }
    // 1 while shown in full, falling linearly to 0 over the fade; 0 after the life.
    double alpha(const Toast& t, double now_s) const;
    const ToastTiming& timing() const { return timing_; }

    // ImGui: a stack of toasts centred near the top of a display display_w_px wide (expires first).
    void draw(double now_s, float display_w_px);

private:
    ToastTiming timing_;
    std::deque<Toast> toasts_;  // newest first
};

}  // namespace riftlab::app::ui
