#include "app/demo/frame_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/common/atomic_file.hpp"
#include "tracker/math.hpp"
#include "tracker/tracker.hpp"
#include "tracker/units.hpp"

namespace riftlab::app::demo {

void FrameLog::add(const FrameRow& row) {
    rows_.push_back(row);
    pending_.push_back(rows_.size() - 1);
    const double age = std::isfinite(row.sample_age_ms) ? std::max(0.0, row.sample_age_ms) : 0.0;
    ++age_bins_[std::min(kAgeBins - 1, static_cast<std::size_t>(age / kAgeBinMs))];
    age_max_ms_ = rows_.size() == 1 ? row.sample_age_ms : std::max(age_max_ms_, row.sample_age_ms);
}

namespace {

// The q-quantile of v (nearest rank: the smallest value with at least q of v at or below it); 0 when empty.
double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    const std::size_t i = std::clamp<std::size_t>(k, 1, v.size()) - 1;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
    return v[i];
}

}  // namespace

FrameLog::AgeQuantiles FrameLog::ageSoFar() const {
    AgeQuantiles a;
    if (rows_.empty()) return a;
    const double n = static_cast<double>(rows_.size());
    const auto at = [&](double q) {  // the upper edge of the bin that holds the nearest-rank quantile
        const long rank = std::max(1L, static_cast<long>(std::ceil(q * n)));
        long seen = 0;
        for (std::size_t b = 0; b < kAgeBins; ++b) {
            seen += age_bins_[b];
            if (seen >= rank) return std::min(age_max_ms_, static_cast<double>(b + 1) * kAgeBinMs);
        }
        return age_max_ms_;
    };
    a.p50_ms = at(0.5);
    a.p99_ms = at(0.99);
    a.max_ms = age_max_ms_;
    return a;
}

void FrameLog::resolve(const tracker::Tracker& tracker) {
    const double newest = tracker.diagnostics().newest_t_s;
    while (!pending_.empty() && rows_[pending_.front()].target_t_s <= newest) {
        FrameRow& r = rows_[pending_.front()];
        const tracker::TrackerPrediction seen = tracker.predict(r.target_t_s);
        r.error_deg = tracker::angleBetween(r.predicted, seen.world_from_head) * kRadToDeg;
        last_error_deg_ = r.error_deg;
        pending_.pop_front();
    }
}

void FrameLog::dropPending() {
    for (std::size_t i : pending_) rows_[i].predicted = Eigen::Quaterniond(0, 0, 0, 0);  // not comparable
    pending_.clear();
}

FrameLog::Summary FrameLog::summary() const {
    Summary s;
    double sum = 0.0;
    std::vector<double> ages;
    ages.reserve(rows_.size());
    for (const FrameRow& r : rows_) {
        s.sample_age_ms_max = std::max(s.sample_age_ms_max, r.sample_age_ms);
        ages.push_back(r.sample_age_ms);
        if (!std::isfinite(r.error_deg)) continue;
        sum += r.error_deg;
        s.worst_deg = std::max(s.worst_deg, r.error_deg);
        ++s.compared;
    }
    s.mean_deg = s.compared ? sum / double(s.compared) : 0.0;
    s.sample_age_ms_p50 = quantile(ages, 0.5);
    s.sample_age_ms_p99 = quantile(ages, 0.99);
    return s;
}

std::string framePngPath(const std::string& dir, long k) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04ld.png", k);
    return (std::filesystem::path(dir) / name).string();
}

Expected<void> writeFrameCsv(const std::string& path, const std::vector<FrameRow>& rows) {
    std::ostringstream out;  // written whole through AtomicFile: never a half-written frames.csv
    out << "frame,t_s,newest_sample_t_s,sample_age_ms,horizon_ms,horizon_used_ms,target_t_s,angular_speed_deg_s,"
           "predicted_vs_observed_error_deg,timewarp,pose_t_s,q_w,q_x,q_y,q_z\n";
    char line[320];
    for (const FrameRow& r : rows) {
        char err[32] = "";
        if (std::isfinite(r.error_deg)) std::snprintf(err, sizeof err, "%.5f", r.error_deg);
        const Eigen::Quaterniond q = tracker::canonical(r.shown);
        std::snprintf(line, sizeof line, "%ld,%.6f,%.6f,%.3f,%.3f,%.3f,%.6f,%.3f,%s,%d,%.6f,%.9f,%.9f,%.9f,%.9f\n",
                      r.frame, r.t_s, r.newest_sample_t_s, r.sample_age_ms, r.horizon_ms, r.horizon_used_ms,
                      r.target_t_s, r.speed_deg_s, err, r.timewarp ? 1 : 0, r.newest_sample_t_s, q.w(), q.x(), q.y(),
                      q.z());
        out << line;
    }
    return writeFileAtomic(path, out.str());
}

}  // namespace riftlab::app::demo
