#include "app/ui/plot_series.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace riftlab::app::ui {

PlotSeries::PlotSeries(std::string label, std::string unit, double window_s)
    : label_(std::move(label)), unit_(std::move(unit)), window_s_(window_s) {}

void PlotSeries::add(double t_s, double value) { add(t_s, value, std::numeric_limits<double>::quiet_NaN()); }

void PlotSeries::add(double t_s, double value, double reference) {
    if (!std::isfinite(t_s) || !std::isfinite(value)) {
        ++rejected_;
        return;
    }
    if (!t_s_.empty() && t_s < t_s_.back()) {  // time went backwards (a new replay): start over
        clear();
    }
    t_s_.push_back(t_s);
    v_.push_back(value);
    ref_.push_back(std::isfinite(reference) ? reference : std::numeric_limits<double>::quiet_NaN());
    if (std::isfinite(reference)) ++references_;
    while (!t_s_.empty() && t_s_.front() < t_s - window_s_) {
        if (std::isfinite(ref_.front())) --references_;
        t_s_.pop_front();
        v_.pop_front();
        ref_.pop_front();
    }
}

void PlotSeries::clear() {
    t_s_.clear();
    v_.clear();
    ref_.clear();
    references_ = 0;
}

double PlotSeries::maxReference() const {
    double m = std::numeric_limits<double>::quiet_NaN();
    for (double r : ref_) {
        if (std::isfinite(r) && !(r <= m)) m = r;
    }
    return m;
}

double PlotSeries::minPositive() const {
    double m = std::numeric_limits<double>::quiet_NaN();
    for (double v : v_) {
        if (v > 0.0 && !(v >= m)) m = v;
    }
    return m;
}

SeriesStats PlotSeries::stats() const {
    SeriesStats s;
    if (v_.empty()) return s;
    s.min = std::numeric_limits<double>::infinity();
    s.max = -std::numeric_limits<double>::infinity();
    double sum = 0.0;
    for (double v : v_) {
        s.min = std::min(s.min, v);
        s.max = std::max(s.max, v);
        sum += v;
    }
    s.count = v_.size();
    s.mean = sum / static_cast<double>(s.count);
    s.last = v_.back();
    return s;
}

std::vector<float> PlotSeries::resampled(std::size_t n) const { return resampledOf(v_, n); }

std::vector<float> PlotSeries::resampledReference(std::size_t n) const {
    return references_ > 0 ? resampledOf(ref_, n) : std::vector<float>();
}

std::vector<float> PlotSeries::resampledOf(const std::deque<double>& values, std::size_t n) const {
    std::vector<float> out;
    if (t_s_.empty() || n == 0) return out;
    out.resize(n);
    const double t_end = t_s_.back();
    const double t_begin = t_end - window_s_;
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double t = n == 1 ? t_end : t_begin + window_s_ * static_cast<double>(i) / static_cast<double>(n - 1);
        while (j + 1 < t_s_.size() && t_s_[j + 1] <= t) ++j;
        // Before the first point: hold the first value (the plot starts flat rather than at zero).
        out[i] = static_cast<float>(values[j]);
    }
    return out;
}

}  // namespace riftlab::app::ui
