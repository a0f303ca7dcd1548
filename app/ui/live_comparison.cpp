#include "app/ui/live_comparison.hpp"

#include <cmath>

#include "tracker/math.hpp"
#include "tracker/units.hpp"

namespace riftlab::app::ui {

namespace {

tracker::PredictionParams withKind(tracker::PredictionParams p, tracker::PredictorKind kind) {
    p.kind = kind;
    return p;
}

}  // namespace

LiveComparison::LiveComparison(const tracker::PredictionParams& params, double plot_window_s) : params_(params) {
    for (std::size_t i = 0; i < kComparedPredictors.size(); ++i) {
        const tracker::PredictorKind kind = kComparedPredictors[i];
        (void)copies_[i].setParams(withKind(params, kind));
        ComparedPredictor c{kind,
                            tracker::predictorName(kind),
                            std::numeric_limits<double>::quiet_NaN(),
                            0.0,
                            0,
                            PlotSeries(tracker::predictorName(kind), "deg", plot_window_s)};
        compared_.push_back(std::move(c));
    }
}

void LiveComparison::setParams(const tracker::PredictionParams& params) {
    tracker::Predictor trial;
    if (!trial.setParams(params)) return;
    params_ = params;
    for (std::size_t i = 0; i < copies_.size(); ++i)
        (void)copies_[i].setParams(withKind(params, kComparedPredictors[i]));
}

void LiveComparison::setPlotWindowS(double window_s) {
    for (ComparedPredictor& c : compared_) c.errors.setWindowS(window_s);
}

void LiveComparison::reset() {
    pending_.clear();
    for (tracker::Predictor& p : copies_) p.reset();
    for (ComparedPredictor& c : compared_) {
        c.last_error_deg = std::numeric_limits<double>::quiet_NaN();
        c.sum_error_deg = 0.0;
        c.scored = 0;
        c.errors.clear();
    }
    fed_t_s_ = -std::numeric_limits<double>::infinity();
}

// The history entries newer than the last fed one go to every copy (the tracker's predictor saw the same).
void LiveComparison::feed(const tracker::Tracker& tracker) {
    const tracker::PoseHistory& h = tracker.history();
    if (h.empty()) return;
    if (h.newest().t_s < fed_t_s_) reset();  // the tracker was reset (a replay seek back): start over
    // A jump forward (a replay seek): the pending targets may have left the history; nothing to compare them with.
    if (std::isfinite(fed_t_s_) && h.newest().t_s - fed_t_s_ > kMaxGapS) pending_.clear();
    std::size_t first = h.size();
    while (first > 0 && h.entry(first - 1).t_s > fed_t_s_) --first;
    for (std::size_t i = first; i < h.size(); ++i) {
        const tracker::PoseEntry& e = h.entry(i);
        for (tracker::Predictor& p : copies_) p.addSample(e.t_s, e.omega_head);
    }
    fed_t_s_ = h.newest().t_s;
}

void LiveComparison::score(const tracker::Tracker& tracker) {
    const double newest = tracker.diagnostics().newest_t_s;
    while (!pending_.empty() && pending_.front().target_t_s <= newest) {
        const Pending& p = pending_.front();
        // As the demo: the selected one against tracker.predict (recentred), the copies against the history.
        const Eigen::Quaterniond seen = tracker.predict(p.target_t_s).world_from_head;
        const tracker::PoseQuery seen_raw = tracker.history().at(p.target_t_s);
        if (seen_raw.status == tracker::PoseStatus::kBeforeStart || seen_raw.status == tracker::PoseStatus::kInvalid) {
            pending_.pop_front();  // older than the history: not observed any more
            continue;
        }
        for (std::size_t i = 0; i < compared_.size(); ++i) {
            const Eigen::Quaterniond& observed = i == selected_ ? seen : seen_raw.pose.world_from_head;
            const double e = tracker::angleBetween(p.predicted[i], observed) * kRadToDeg;
            if (!std::isfinite(e)) continue;
            ComparedPredictor& c = compared_[i];
            c.last_error_deg = e;
            c.sum_error_deg += e;
            ++c.scored;
            c.errors.add(p.target_t_s, e);
        }
        pending_.pop_front();
    }
}

void LiveComparison::update(const tracker::Tracker& tracker, double target_t_s) {
    const tracker::PoseHistory& h = tracker.history();
    if (h.empty()) return;
    feed(tracker);
    // The tracker's recenter rotation, from its newest pose recentred and raw: a change makes the pending
    // predictions of the selected one incomparable (the demo drops them too).
    const Eigen::Quaterniond recenter =
        tracker.predict(h.newest().t_s).world_from_head * h.newest().world_from_head.conjugate();
    if (tracker::angleBetween(recenter, recenter_) > 1e-9) {
        pending_.clear();
        recenter_ = recenter;
    }
    std::size_t selected = 0;
    for (std::size_t i = 0; i < kComparedPredictors.size(); ++i) {
        if (kComparedPredictors[i] == tracker.params().prediction.kind) selected = i;
    }
    if (selected != selected_) pending_.clear();
    selected_ = selected;
    score(tracker);
    if (!std::isfinite(target_t_s)) return;
    Pending p;
    p.target_t_s = target_t_s;
    const double horizon_s = target_t_s - h.newest().t_s;
    for (std::size_t i = 0; i < copies_.size(); ++i) {
        p.predicted[i] = i == selected_     ? tracker.predict(target_t_s).world_from_head
                         : horizon_s > 1e-9 ? copies_[i].predict(h.newest().world_from_head, horizon_s)
                                            : h.at(target_t_s).pose.world_from_head;
    }
    pending_.push_back(p);
    // A source that stopped (the end of a log) scores nothing: keep the newest predictions only.
    while (pending_.size() > kMaxPending) pending_.pop_front();
}

}  // namespace riftlab::app::ui
