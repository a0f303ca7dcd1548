// The demo's per-frame record (frames.csv) and the prediction-error bookkeeping behind it: each frame's predicted
// orientation is compared with what the tracker later estimates for the frame's target time, once the samples have
// reached it. Times in s on the source's timeline; angles in the CSV in deg, durations in ms.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace riftlab::tracker {
class Tracker;
}

namespace riftlab::app::demo {

// A frame's row of the CSV; the error is filled in once the tracker has seen the target time.
struct FrameRow {
    long frame = 0;
    double t_s = 0.0;                // s, the loop's clock when the frame was drawn
    double newest_sample_t_s = 0.0;  // s
    double sample_age_ms = 0.0;      // ms, clock at the pose query minus newest sample
    double horizon_ms = 0.0;         // ms, target time minus newest sample
    double horizon_used_ms = 0.0;    // ms, what the predictor applied (after clamping and shortening)
    double target_t_s = 0.0;         // s, when the left eye's photons are seen (or newest + fixed horizon)
    double speed_deg_s = 0.0;        // deg/s
    Eigen::Quaterniond predicted = Eigen::Quaterniond::Identity();
    // world_from_head shown for the newest sample (newest_sample_t_s), before prediction, recentred
    Eigen::Quaterniond shown = Eigen::Quaterniond::Identity();
    double error_deg = std::numeric_limits<double>::quiet_NaN();  // predicted vs observed at target_t_s
    bool timewarp = false;
};

// The whole run's rows and which of them still wait for the tracker to reach their target time.
class FrameLog {
public:
    void add(const FrameRow& row);
    // Scores the waiting rows whose target time the tracker's newest sample has reached.
    void resolve(const tracker::Tracker& tracker);
    // After a recentre the earlier predictions are in another frame: never scored.
    void dropPending();
    double lastErrorDeg() const { return last_error_deg_; }
    const std::vector<FrameRow>& rows() const { return rows_; }

    struct Summary {
        double mean_deg = 0.0, worst_deg = 0.0;
        double sample_age_ms_p50 = 0.0, sample_age_ms_p99 = 0.0, sample_age_ms_max = 0.0;  // over every row, exact
        long compared = 0;
    };
    Summary summary() const;

    // The newest-sample age over the run so far, for the UI (every frame, in constant time): p50 and p99 from a
    // histogram of 0.01 ms bins up to 100 ms (ages beyond count in its last bin), the max exact. NaN before a row.
    struct AgeQuantiles {
        double p50_ms = std::numeric_limits<double>::quiet_NaN();
        double p99_ms = std::numeric_limits<double>::quiet_NaN();
        double max_ms = std::numeric_limits<double>::quiet_NaN();
    };
    AgeQuantiles ageSoFar() const;

private:
    std::vector<FrameRow> rows_;
    std::deque<std::size_t> pending_;
    static constexpr double kAgeBinMs = 0.01;
    static constexpr std::size_t kAgeBins = 10000;  // 0 to 100 ms
    std::vector<long> age_bins_ = std::vector<long>(kAgeBins, 0);
    double age_max_ms_ = std::numeric_limits<double>::quiet_NaN();
    double last_error_deg_ = std::numeric_limits<double>::quiet_NaN();
};

// frames.csv, written whole through AtomicFile.
Expected<void> writeFrameCsv(const std::string& path, const std::vector<FrameRow>& rows);
// "<dir>/frame_NNNN.png"
std::string framePngPath(const std::string& dir, long k);

}  // namespace riftlab::app::demo
