// Scrolling time series for the live plots: (t_s, value) pairs kept for the last `window_s` seconds, with the
// min / max / mean the plot labels show, and optionally a reference per point (a bound as it was at that time: the
// plot draws it sample by sample, never today's value across the history). Pure (no ImGui), so tests can check it.
// Times in s; values and references in the unit named by the plot.
#pragma once

#include <cstddef>
#include <deque>
#include <string>
#include <vector>

namespace riftlab::app::ui {

struct SeriesStats {
    double min = 0.0;
    double max = 0.0;
    double mean = 0.0;
    double last = 0.0;
    std::size_t count = 0;
};

class PlotSeries {
public:
    PlotSeries(std::string label, std::string unit, double window_s = 5.0);

    // Appends a point; drops points older than t_s - window_s. Non-finite values are counted, not stored.
    void add(double t_s, double value);
    // The same with the point's reference (NaN: none at this point).
    void add(double t_s, double value, double reference);
    void clear();
    void setWindowS(double window_s) { window_s_ = window_s; }

    const std::string& label() const { return label_; }
    const std::string& unit() const { return unit_; }
    double windowS() const { return window_s_; }
    std::size_t size() const { return t_s_.size(); }
    long rejected() const { return rejected_; }
    SeriesStats stats() const;

    // Values resampled onto n evenly spaced times ending at the newest point (the last window_s seconds), holding
    // the previous value between points; empty when there are no points. What ImGui::PlotLines draws.
    std::vector<float> resampled(std::size_t n) const;
    // The references resampled the same way (NaN where a point had none); empty when no point has one.
    std::vector<float> resampledReference(std::size_t n) const;
    bool hasReference() const { return references_ > 0; }
    double maxReference() const;  // over the kept points; NaN when none
    // The smallest value above zero (for a log axis); NaN when none.
    double minPositive() const;

private:
    std::vector<float> resampledOf(const std::deque<double>& values, std::size_t n) const;

    std::string label_;
    std::string unit_;
    double window_s_;
    std::deque<double> t_s_;
    std::deque<double> v_;
    std::deque<double> ref_;      // per point, NaN: none
    std::size_t references_ = 0;  // finite entries of ref_
    long rejected_ = 0;
};

}  // namespace riftlab::app::ui
