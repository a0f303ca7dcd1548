// What the wearer sees, judged against the ground truth (docs/orientation.md, "Measured: riftlab eval stability").
// Runs the tracker over samples as `riftlab demo --replay` does and compares the display orientation
// (Tracker::displayWorldFromHead: what is rendered) with the true world_from_head:
//  - the view's heading is aligned once to the truth at the first sample with truth at or after align_at_s (one
//    rotation R about world up, kept for the whole input: the view starts where the user faces, so only that
//    constant heading is free); the display error of a sample is angle(R D_k T_k^-1), D the display and T the truth;
//  - apparent world motion: E_k = R D_k T_k^-1 (how the shown world is turned against the real one); over a window
//    ending at sample k and starting at the last sample j with truth at or before t_k - world_window_s, the motion
//    is angle(E_k E_j^-1) / (t_k - t_j), compared with the display limiter's bound computed from the TRUE head speed:
//    the integral over the window of DisplayOrientation::boundRadS(judge, |w_true|) dt, |w_true| per sample
//    interval from the truth's rotation over a span of speed_span_s centred on it (20 ms: the optical truth's noise
//    is not head motion), judge the limiter's default parameters (the perception bound). Independent of R.
// The limiter self-check of earlier versions is kept (LimiterCheck): per sample c_k = angle between D_k and
// D_(k-1) exp(omega_k dt_k), omega_k the bias-corrected rate the tracker integrated, summed over sliding windows and
// compared with the summed bound of the filter's own speed. It checks the limiter against itself, not the view
// against the truth. Frames: world is the tracker's (frames.hpp: +Y up, -Z magnetic north). Units: s; results in
// deg and deg/s. Pure.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "tracker/imu_sample.hpp"
#include "tracker/tracker.hpp"

namespace riftlab::tracker::eval {

struct StabilityParams {
    double window_s = 0.1;        // s, sliding window of the limiter self-check
    double skip_start_s = 0.5;    // s, windows (both checks) ending before this are not scored
    double align_at_s = 0.5;      // s, the view's heading is aligned to the truth at the first truth sample from here
    double world_window_s = 0.1;  // s, window of the apparent world motion (the app picks 1 s for optical truth)
    double after_s = 30.0;        // s, mean error of the samples after this too
    double within_deg = 1.0;      // deg, the error time_to_within_s waits for
    double margin_deg_s = 0.5;    // deg/s, tolerance of windows_over_margin
    double speed_span_s = 0.02;   // s, span the true head speed is measured over
    // The bound the apparent world motion is judged by: the display limiter's bound function with these parameters
    // (DisplayParams{}: the perception thresholds of docs/orientation.md), fed the true head speed.
    // Not the tracker's own params.display: a loosened limiter must not loosen its judge.
    DisplayParams judge;
};

// The limiter self-check (the display correction against the bound of the filter's own speed).
struct LimiterCheck {
    double max_correction_deg_s = 0.0;   // deg/s, largest windowed correction speed
    double p99_correction_deg_s = 0.0;   // deg/s, its 99th percentile over the windows
    double max_correction_at_s = 0.0;    // s since the first sample, end of that window
    long windows_over_bound = 0;         // windows whose correction exceeds the bound's integral over the window
    long windows = 0;                    // scored windows (one per sample after skip_start_s)
    double max_bound_deg_s = 0.0;        // deg/s, largest windowed bound (for the plot's scale)
    double total_correction_deg = 0.0;   // deg, all corrections summed over the scored time
    double pending_error_end_deg = 0.0;  // deg, display-to-filter angle still to be corrected at the end
    // Per scored window (end time since the first sample, s; correction and bound speed, deg/s), for plots.
    std::vector<double> t_s;
    std::vector<float> correction_deg_s;
    std::vector<float> bound_deg_s;
};

// The display against the truth.
struct TruthCheck {
    long samples = 0;                 // accepted samples with truth: the ones scored
    double align_at_s = 0.0;          // s since the first sample: where the heading was aligned
    double align_heading_deg = 0.0;   // deg, R's angle about up (positive: counter-clockwise seen from above)
    double sum_err_deg = 0.0;         // deg, the errors summed (for pooling over samples)
    double mean_err_deg = 0.0;        // deg, mean display error over the scored samples
    double p99_err_deg = 0.0;         // deg, its 99th percentile
    double max_err_deg = 0.0;         // deg, largest
    long samples_after = 0;           // scored samples after after_s
    double sum_err_after_deg = 0.0;   // deg
    double mean_err_after_deg = 0.0;  // deg, mean over those (NaN when there are none)
    // Largest per-input mean after after_s (per input: its own; pooled: the worst input's). NaN when none.
    double max_file_mean_err_after_deg = 0.0;
    // s since the first sample: the time of the first scored sample after the last one at or over within_deg (the
    // first scored sample's time when none is over); nullopt when the last scored sample is at or over within_deg.
    // Pooled: the largest over the inputs, nullopt when one never gets there.
    std::optional<double> time_to_within_s;
    double world_motion_max_deg_s = 0.0;           // deg/s, largest windowed apparent world motion
    double world_motion_max_at_s = 0.0;            // s since the first sample, end of that window
    double world_motion_bound_at_max_deg_s = 0.0;  // deg/s, the bound (true speed) of that window
    double world_motion_p99_deg_s = 0.0;           // deg/s, 99th percentile over the windows
    long windows = 0;                              // scored windows
    long windows_over_bound = 0;                   // windows whose motion exceeds the bound integrated over the window
    long windows_over_margin = 0;                  // windows whose motion exceeds the bound plus margin_deg_s
    long windows_skipped = 0;                      // windows not scored: spanning over 1.5 windows (a gap)
    double max_bound_deg_s = 0.0;                  // deg/s, largest windowed bound (for the plot's scale)
    double world_window_s = 0.0;                   // s, the window used
    // Series: per scored sample (time, error) and per scored window (end time, motion, bound), for plots and the
    // pooled percentiles.
    std::vector<double> t_s;
    std::vector<float> err_deg;
    std::vector<double> window_t_s;
    std::vector<float> motion_deg_s;
    std::vector<float> bound_deg_s;
};

struct StabilityResult {
    std::string name;
    long samples = 0;  // samples the tracker accepted
    LimiterCheck limiter;
    std::optional<TruthCheck> truth;  // nullopt without truth at or after align_at_s
    // The display (world_from_head, not aligned) and the truth per accepted sample, with its time since the first
    // sample; filled only when asked for (keep_poses), e.g. to compare with `riftlab demo`'s frames.csv.
    std::vector<double> pose_t_s;
    std::vector<Eigen::Quaterniond> display_world_from_head;
};

// Runs a fresh Tracker(params) over the samples. truth_world_from_head: empty (no truth) or one per sample, the
// true world_from_head in the tracker's world frame, NaN coefficients where there is none (an optical gap).
// Samples are fed as they are (callers rebase the time as the replay does).
StabilityResult evaluateStability(const std::string& name, const std::vector<ImuSample>& samples,
                                  const std::vector<Eigen::Quaterniond>& truth_world_from_head,
                                  const TrackerParams& params, const StabilityParams& sp = {}, bool keep_poses = false);

// The inputs pooled (`name` "pooled"). Limiter: max (and where), p99, windows summed. Truth (over the inputs that
// have it): means and p99 over all scored samples together (not a mean of the per-input means), the worst input's
// mean after after_s, the largest time_to_within_s, the largest world motion, windows summed.
StabilityResult poolStability(const std::vector<StabilityResult>& results);

}  // namespace riftlab::tracker::eval
