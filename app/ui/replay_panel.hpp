// Replay mode: a log loaded into memory, a timeline, and the whole-log prediction evaluation (mean / p99 / worst
// error per predictor, the paper's protocol) re-run whenever a parameter changes, with the time the re-evaluation
// took. With the replayed source's transport (app/sources/sample_source.hpp: ReplayTransport) the panel is its own
// ImGui window "Replay" whose top holds play / pause, step (one frame), loop, speed (0.25x-4x), a time slider that
// follows playback and seeks (on release), an "end of log" banner (and a toast), then the predictor table.
// Without a transport the slider scrubs (the demo renders the log's pose at the scrubbed time).
// Orientation in world_from_head; times in s.
//
// How to wire (the demo loop): once, after load(): replay.setTransport(source.transport()); tuning.setReplayPanel(
// &replay) (TuningUi::draw then draws the window and hands its toasts to the panel). Nothing per frame.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/config/config.hpp"
#include "app/sources/sample_source.hpp"
#include "base/expected.hpp"
#include "tracker/eval/prediction_eval.hpp"
#include "tracker/log/imu_log.hpp"

namespace riftlab::app::ui {

struct ReplayEvalRow {
    std::string predictor;  // "none", "velocity", "acceleration", "adaptive"
    double horizon_ms = 0.0;
    double mean_deg = 0.0;
    double p99_deg = 0.0;
    double worst_deg = 0.0;
};

// Evaluates every predictor over the whole log with the config's prediction parameters and horizon.
using ReplayEvaluator = std::function<Expected<std::vector<ReplayEvalRow>>(const AppConfig& config)>;

// The paper's protocol over the track (tracker/eval/prediction_eval) for the four predictors, each with the config's
// prediction parameters (method switched), at the horizon horizon.fixed_ms.
ReplayEvaluator makeReplayEvaluator(std::shared_ptr<const tracker::eval::OrientationTrack> track);

class ReplayPanel {
public:
    // Loads the log and runs the filter once over it (the timeline). The evaluator is given the loaded log.
    Expected<void> load(const std::string& path, const AppConfig& config);
    void setEvaluator(ReplayEvaluator evaluator) { evaluator_ = std::move(evaluator); }
    bool loaded() const { return !t_s_.empty(); }
    const tracker::log::ImuLog& log() const { return log_; }
    // The filter's output over the whole log (run once at load), which the evaluation re-uses.
    std::shared_ptr<const tracker::eval::OrientationTrack> track() const { return track_; }

    // Re-runs the evaluation now; returns its wall time in s (also shown in the panel).
    Expected<double> evaluate(const AppConfig& config);
    const std::vector<ReplayEvalRow>& rows() const { return rows_; }
    double lastEvalS() const { return last_eval_s_; }

    // The timeline: the scrubbed time and the filter's orientation there.
    double durationS() const { return t_s_.empty() ? 0.0 : t_s_.back() - t_s_.front(); }
    double scrubS() const { return scrub_s_; }
    void setScrubS(double t_rel_s);
    Eigen::Quaterniond scrubOrientation() const;
    double scrubSpeedDegS() const;

    // Playback control of the replayed source (nullptr: the scrub slider of old). Not owned.
    void setTransport(ReplayTransport* transport) { transport_ = transport; }
    ReplayTransport* transport() const { return transport_; }
    // Where "end of log" and evaluation errors go (TuningUi sets its own). Not owned.
    void setToasts(class Toasts* toasts) { toasts_ = toasts; }

    // ImGui: the transport row, the timeline and the table; re-evaluates when config_changed (a slider moved).
    void draw(const AppConfig& config, bool config_changed);
    // The same in its own window at (x, y), w wide (the top of the display, between the panels).
    void drawWindow(const AppConfig& config, bool config_changed, float x, float y, float w);

private:
    std::size_t indexAt(double t_rel_s) const;
    void drawTransport();
    void drawTable();

    tracker::log::ImuLog log_;
    std::string path_;
    std::shared_ptr<const tracker::eval::OrientationTrack> track_;  // the filter's output over the log
    std::vector<double> t_s_;
    std::vector<float> speed_deg_s_;  // decimated for the timeline plot
    double scrub_s_ = 0.0;
    ReplayEvaluator evaluator_;
    std::vector<ReplayEvalRow> rows_;
    double last_eval_s_ = 0.0;
    std::string error_;
    ReplayTransport* transport_ = nullptr;
    class Toasts* toasts_ = nullptr;
    bool dragging_ = false;  // the time slider is held: it shows drag_s_, seeks on release
    float drag_s_ = 0.0f;
    bool end_shown_ = false;  // the "end of log" toast was pushed for this end
};

}  // namespace riftlab::app::ui
