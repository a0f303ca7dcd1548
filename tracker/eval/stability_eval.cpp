#include "tracker/eval/stability_eval.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "tracker/frames.hpp"
#include "tracker/math.hpp"
#include "tracker/units.hpp"

namespace riftlab::tracker::eval {

namespace {

struct Step {
    double t_s;
    double dt_s;
    double correction_rad;
    double bound_rad;
};

double percentile99(std::vector<float> v) {
    if (v.empty()) return 0.0;
    const std::size_t k = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(v.size()))) - 1;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

// One accepted sample with truth: its time since the first sample, the display and the truth (world_from_head).
struct Scored {
    double t_s;
    Eigen::Quaterniond display;
    Eigen::Quaterniond truth;
};

// The display against the truth over the accepted samples with truth (in time order).
std::optional<TruthCheck> truthCheck(const std::vector<Scored>& s, const StabilityParams& sp) {
    const auto first_aligned =
        std::find_if(s.begin(), s.end(), [&](const Scored& x) { return x.t_s >= sp.align_at_s; });
    if (first_aligned == s.end()) return std::nullopt;
    TruthCheck c;
    c.samples = static_cast<long>(s.size());
    c.align_at_s = first_aligned->t_s;
    c.world_window_s = sp.world_window_s;
    // R: the heading (twist about up) of truth * display^-1 at the alignment sample.
    const Eigen::Quaterniond e0 = first_aligned->truth * first_aligned->display.conjugate();
    const double yaw = 2.0 * std::atan2(e0.vec().dot(kUpWorld), e0.w());
    c.align_heading_deg = std::remainder(yaw, 2.0 * kPi) * kRadToDeg;
    const Eigen::Quaterniond r = quatFromAxisAngle(kUpWorld, yaw);

    // Errors per sample, E_k = R D_k T_k^-1, and the bound of the true speed integrated (prefix sums, rad).
    const double within_rad = sp.within_deg * kDegToRad;
    std::vector<Eigen::Quaterniond> e(s.size());
    std::vector<double> bound_sum(s.size(), 0.0);
    c.t_s.reserve(s.size());
    c.err_deg.reserve(s.size());
    std::optional<std::size_t> last_over;
    for (std::size_t k = 0; k < s.size(); ++k) {
        e[k] = (r * s[k].display * s[k].truth.conjugate()).normalized();
        const double err = rotationAngle(e[k]);
        const double err_deg = err * kRadToDeg;
        c.sum_err_deg += err_deg;
        c.max_err_deg = std::max(c.max_err_deg, err_deg);
        if (s[k].t_s > sp.after_s) {
            c.sum_err_after_deg += err_deg;
            ++c.samples_after;
        }
        if (err >= within_rad) last_over = k;
        c.t_s.push_back(s[k].t_s);
        c.err_deg.push_back(static_cast<float>(err_deg));
    }
    // The true speed of each interval (k-1, k): the truth's rotation over a span of at least speed_span_s centred
    // on it (from the last sample at or before its middle minus half the span to the first at or after its middle
    // plus half; clamped to the ends): the optical truth's noise would otherwise pass for head motion.
    const double half = 0.5 * sp.speed_span_s;
    std::size_t a = 0, b = 0;
    for (std::size_t k = 1; k < s.size(); ++k) {
        const double dt = s[k].t_s - s[k - 1].t_s;
        const double mid = 0.5 * (s[k].t_s + s[k - 1].t_s);
        while (a + 1 < k && s[a + 1].t_s <= mid - half) ++a;
        if (b < k) b = k;
        while (b + 1 < s.size() && s[b].t_s < mid + half) ++b;
        const double span = s[b].t_s - s[a].t_s;
        const double speed = span > 0.0 ? rotationAngle(s[b].truth * s[a].truth.conjugate()) / span : 0.0;
        bound_sum[k] = bound_sum[k - 1] + DisplayOrientation::boundRadS(sp.judge, speed) * dt;
    }
    const double n = static_cast<double>(s.size());
    c.mean_err_deg = c.sum_err_deg / n;
    c.p99_err_deg = percentile99(c.err_deg);
    c.mean_err_after_deg = c.samples_after > 0 ? c.sum_err_after_deg / static_cast<double>(c.samples_after)
                                               : std::numeric_limits<double>::quiet_NaN();
    c.max_file_mean_err_after_deg = c.mean_err_after_deg;
    if (!last_over) {
        c.time_to_within_s = s.front().t_s;
    } else if (*last_over + 1 < s.size()) {
        c.time_to_within_s = s[*last_over + 1].t_s;
    }

    // World motion over windows [t_j, t_k], j the last sample at or before t_k - w; spans over 1.5 w (a gap in the
    // samples or the truth) are not scored.
    const double w = sp.world_window_s;
    const double margin_rad_s = sp.margin_deg_s * kDegToRad;
    std::size_t j = 0;
    for (std::size_t k = 1; k < s.size(); ++k) {
        const double start = s[k].t_s - w;
        if (!(s[0].t_s <= start)) continue;  // no sample a window back yet
        while (j + 1 < k && s[j + 1].t_s <= start) ++j;
        if (s[k].t_s < sp.skip_start_s) continue;
        const double span = s[k].t_s - s[j].t_s;
        if (span > 1.5 * w) {
            ++c.windows_skipped;
            continue;
        }
        const double motion = rotationAngle(e[k] * e[j].conjugate());
        const double bound = bound_sum[k] - bound_sum[j];
        ++c.windows;
        // 1e-9 rad: rounding of the prefix sums and the angles, far below any perceptible motion.
        if (motion > bound + 1e-9) ++c.windows_over_bound;
        if (motion > bound + margin_rad_s * span + 1e-9) ++c.windows_over_margin;
        const double motion_deg_s = motion / span * kRadToDeg;
        const double bound_deg_s = bound / span * kRadToDeg;
        if (motion_deg_s > c.world_motion_max_deg_s) {
            c.world_motion_max_deg_s = motion_deg_s;
            c.world_motion_max_at_s = s[k].t_s;
            c.world_motion_bound_at_max_deg_s = bound_deg_s;
        }
        c.max_bound_deg_s = std::max(c.max_bound_deg_s, bound_deg_s);
        c.window_t_s.push_back(s[k].t_s);
        c.motion_deg_s.push_back(static_cast<float>(motion_deg_s));
        c.bound_deg_s.push_back(static_cast<float>(bound_deg_s));
    }
    c.world_motion_p99_deg_s = percentile99(c.motion_deg_s);
    return c;
}

}  // namespace

StabilityResult evaluateStability(const std::string& name, const std::vector<ImuSample>& samples,
                                  const std::vector<Eigen::Quaterniond>& truth_world_from_head,
                                  const TrackerParams& params, const StabilityParams& sp, bool keep_poses) {
    StabilityResult r;
    r.name = name;
    LimiterCheck& lim = r.limiter;
    const bool have_truth = !truth_world_from_head.empty() && truth_world_from_head.size() == samples.size();
    Tracker tracker(params);
    std::deque<Step> window;
    std::vector<Scored> scored;
    if (have_truth) scored.reserve(samples.size());
    double sum_c = 0.0, sum_b = 0.0, sum_dt = 0.0;
    double t0 = 0.0;
    bool have_t0 = false;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const ImuSample& s = samples[i];
        const Eigen::Quaterniond before = tracker.display().worldFromImu();
        const bool was_initialized = tracker.display().initialized();
        if (!sampleUsed(tracker.addSample(s))) continue;  // skipped: nothing shown changed
        ++r.samples;
        if (!have_t0) {
            t0 = tracker.fusion().timeS();
            have_t0 = true;
        }
        const double t = tracker.fusion().timeS() - t0;
        const Eigen::Quaterniond shown = tracker.displayWorldFromHead();
        if (keep_poses) {
            r.pose_t_s.push_back(t);
            r.display_world_from_head.push_back(shown);
        }
        if (have_truth && isFinite(truth_world_from_head[i])) {
            scored.push_back({t, shown, truth_world_from_head[i].normalized()});
        }
        if (!was_initialized) continue;
        // A reconnect's re-acquisition is not a correction of the view (the head turned unseen and the display keeps
        // its offset to the filter): the limiter's check leaves those samples out.
        if (tracker.fusion().diagnostics().reacquiring) continue;
        const double dt = tracker.fusion().diagnostics().dt_s;
        const Eigen::Vector3d omega = tracker.fusion().angularVelocityImu();
        const Eigen::Quaterniond integrated = before * quatFromRotationVector(omega * dt);
        const double c = rotationAngle(tracker.display().worldFromImu() * integrated.conjugate());
        const double b = DisplayOrientation::correctionBoundRadS(params.display, omega.norm()) * dt;
        window.push_back({t, dt, c, b});
        sum_c += c;
        sum_b += b;
        sum_dt += dt;
        while (!window.empty() && window.front().t_s <= t - sp.window_s) {
            sum_c -= window.front().correction_rad;
            sum_b -= window.front().bound_rad;
            sum_dt -= window.front().dt_s;
            window.pop_front();
        }
        if (t < sp.skip_start_s) continue;
        lim.total_correction_deg += c * kRadToDeg;
        // The window's span: the intervals of its samples (about window_s once the window is full).
        const double span = std::max(sum_dt, 1e-9);
        const double speed = std::max(0.0, sum_c) / span * kRadToDeg;
        const double bound = std::max(0.0, sum_b) / span * kRadToDeg;
        ++lim.windows;
        // Rounding of the running sums and of the angle (acos near 1) is far below 1e-9 rad per window.
        if (sum_c > sum_b + 1e-9) ++lim.windows_over_bound;
        if (speed > lim.max_correction_deg_s) {
            lim.max_correction_deg_s = speed;
            lim.max_correction_at_s = t;
        }
        lim.max_bound_deg_s = std::max(lim.max_bound_deg_s, bound);
        lim.t_s.push_back(t);
        lim.correction_deg_s.push_back(static_cast<float>(speed));
        lim.bound_deg_s.push_back(static_cast<float>(bound));
    }
    lim.p99_correction_deg_s = percentile99(lim.correction_deg_s);
    lim.pending_error_end_deg = tracker.diagnostics().display_pending_error_rad * kRadToDeg;
    if (!scored.empty()) r.truth = truthCheck(scored, sp);
    return r;
}

StabilityResult poolStability(const std::vector<StabilityResult>& results) {
    StabilityResult p;
    p.name = "pooled";
    LimiterCheck& pl = p.limiter;
    std::vector<float> all;
    for (const StabilityResult& r : results) {
        const LimiterCheck& l = r.limiter;
        all.insert(all.end(), l.correction_deg_s.begin(), l.correction_deg_s.end());
        pl.windows += l.windows;
        pl.windows_over_bound += l.windows_over_bound;
        p.samples += r.samples;
        pl.total_correction_deg += l.total_correction_deg;
        pl.max_bound_deg_s = std::max(pl.max_bound_deg_s, l.max_bound_deg_s);
        pl.pending_error_end_deg = std::max(pl.pending_error_end_deg, l.pending_error_end_deg);
        if (l.max_correction_deg_s > pl.max_correction_deg_s) {
            pl.max_correction_deg_s = l.max_correction_deg_s;
            pl.max_correction_at_s = l.max_correction_at_s;
        }
    }
    pl.p99_correction_deg_s = percentile99(std::move(all));

    std::vector<float> errs, motions;
    TruthCheck t;
    bool any = false, all_within = true;
    double max_within = 0.0;
    t.max_file_mean_err_after_deg = std::numeric_limits<double>::quiet_NaN();
    for (const StabilityResult& r : results) {
        if (!r.truth) continue;
        const TruthCheck& c = *r.truth;
        if (!any) t.world_window_s = c.world_window_s;
        if (t.world_window_s != c.world_window_s) t.world_window_s = 0.0;  // mixed windows: no single one
        any = true;
        errs.insert(errs.end(), c.err_deg.begin(), c.err_deg.end());
        motions.insert(motions.end(), c.motion_deg_s.begin(), c.motion_deg_s.end());
        t.samples += c.samples;
        t.sum_err_deg += c.sum_err_deg;
        t.max_err_deg = std::max(t.max_err_deg, c.max_err_deg);
        t.samples_after += c.samples_after;
        t.sum_err_after_deg += c.sum_err_after_deg;
        if (c.samples_after > 0 && !(c.mean_err_after_deg <= t.max_file_mean_err_after_deg)) {  // NaN-safe max
            t.max_file_mean_err_after_deg = c.mean_err_after_deg;
        }
        if (c.time_to_within_s) {
            max_within = std::max(max_within, *c.time_to_within_s);
        } else {
            all_within = false;
        }
        if (c.world_motion_max_deg_s > t.world_motion_max_deg_s) {
            t.world_motion_max_deg_s = c.world_motion_max_deg_s;
            t.world_motion_max_at_s = c.world_motion_max_at_s;
            t.world_motion_bound_at_max_deg_s = c.world_motion_bound_at_max_deg_s;
        }
        t.windows += c.windows;
        t.windows_over_bound += c.windows_over_bound;
        t.windows_over_margin += c.windows_over_margin;
        t.windows_skipped += c.windows_skipped;
        t.max_bound_deg_s = std::max(t.max_bound_deg_s, c.max_bound_deg_s);
    }
    if (!any) return p;
    t.mean_err_deg = t.samples > 0 ? t.sum_err_deg / static_cast<double>(t.samples) : 0.0;
    t.p99_err_deg = percentile99(std::move(errs));
    t.mean_err_after_deg = t.samples_after > 0 ? t.sum_err_after_deg / static_cast<double>(t.samples_after)
                                               : std::numeric_limits<double>::quiet_NaN();
    if (all_within) t.time_to_within_s = max_within;
    t.world_motion_p99_deg_s = percentile99(std::move(motions));
    p.truth = std::move(t);
    return p;
}

}  // namespace riftlab::tracker::eval
