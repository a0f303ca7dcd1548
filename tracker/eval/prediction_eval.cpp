#include "tracker/eval/prediction_eval.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "tracker/frames.hpp"
#include "tracker/math.hpp"
#include "tracker/units.hpp"

namespace riftlab::tracker::eval {

namespace {

// Normalised linear interpolation; exact enough between neighbouring filter outputs (a few mrad apart).
Eigen::Quaterniond nlerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double u) {
    const double sign = a.coeffs().dot(b.coeffs()) < 0.0 ? -1.0 : 1.0;
    Eigen::Quaterniond q;
    q.coeffs() = (1.0 - u) * a.coeffs() + (u * sign) * b.coeffs();
    q.coeffs() *= 1.0 / std::sqrt(q.coeffs().squaredNorm());  // one division, not four
    return q;
}

// Angle between two unit quaternions, rad.
inline double angleUnit(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
    const double d = std::abs(a.coeffs().dot(b.coeffs()));
    return d >= 1.0 ? 0.0 : 2.0 * std::acos(d);
}

// Walks an index forward so that samples[j - 1].t_s < target <= samples[j].t_s, and interpolates there.
struct TruthCursor {
    std::size_t j = 1;
    Eigen::Quaterniond at(const OrientationSamples& s, double target) {
        const std::vector<double>& t = s.t_s;
        while (j < t.size() && t[j] < target) ++j;
        const double u = (target - t[j - 1]) / (t[j] - t[j - 1]);
        return nlerp(s.world_from_head[j - 1], s.world_from_head[j], std::clamp(u, 0.0, 1.0));
    }
};

// 2 asin(sn) for sn = sqrt(s2) = sin(angle / 2), w = |cos(angle / 2)|: a series below sn = 0.2 (error < 1e-9 rad),
// atan2 above. The branch tests s2, so the square root overlaps the polynomial.
inline double angleOfSinHalf(double s2, double w) {
    const double sn = std::sqrt(s2);
    if (s2 < 0.04) return 2.0 * sn * (1.0 + s2 * (1.0 / 6 + s2 * (3.0 / 40 + s2 * (5.0 / 112 + s2 * (35.0 / 1152)))));
    return 2.0 * std::atan2(sn, w);
}

// Angle between exp(r) and the unit quaternion d, rad. cos(|r|/2) and sin(|r|/2)/|r| from their series below 1 rad
// (error < 1e-12): the evaluation runs this for every sample, predictor and horizon.
inline double angleExpTo(const Eigen::Vector3d& r, const Eigen::Quaterniond& d) {
    const double t2 = r.squaredNorm();
    double c, k;
    if (t2 < 1.0) {
        const double x2 = 0.25 * t2;  // (theta / 2)^2
        c = 1.0 - x2 * (0.5 - x2 * (1.0 / 24 - x2 * (1.0 / 720 - x2 * (1.0 / 40320 - x2 / 3628800.0))));
        k = 0.5 * (1.0 - x2 * (1.0 / 6 - x2 * (1.0 / 120 - x2 * (1.0 / 5040 - x2 * (1.0 / 362880 - x2 / 39916800.0)))));
    } else {
        const double t = std::sqrt(t2);
        c = std::cos(0.5 * t);
        k = std::sin(0.5 * t) / t;
    }
    // Vector part of exp(r)^-1 * d is sin(angle / 2) without cancellation; asin by its series below 0.2.
    const Eigen::Vector3d kr = k * r;
    const double w = std::abs(c * d.w() + kr.dot(d.vec()));
    const Eigen::Vector3d v = c * d.vec() - d.w() * kr - kr.cross(d.vec());
    return angleOfSinHalf(v.squaredNorm(), w);
}

// Order key of a float: unsigned comparison of keys is the order of the values (negatives reversed below zero).
inline std::uint32_t orderKey(float f) {
    std::uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
constexpr int kBinShift = 20;  // 4096 bins: sign, exponent and 3 mantissa bits (1/8 octave)

// 0-based index of the 99th percentile (nearest rank) among count values.
inline std::size_t p99Index(long count) {
    const std::size_t rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(count)));
    return std::min(static_cast<std::size_t>(count) - 1, rank == 0 ? 0 : rank - 1);
}

// The order key where the histogram bin holding the value of 0-based rank `rank` starts.
std::uint32_t floorOfRank(const std::vector<std::uint32_t>& hist, std::uint64_t rank) {
    std::uint64_t cum = 0;
    std::size_t bin = 0;
    while (bin + 1 < hist.size() && cum + hist[bin] <= rank) cum += hist[bin++];
    return static_cast<std::uint32_t>(bin) << kBinShift;
}

}  // namespace

OrientationTrack runFilter(const std::string& name, const std::vector<ImuSample>& samples, const FusionParams& params,
                           const std::vector<bool>& movement, const DisplayParams& display) {
    return runFilterOver(
        name, samples.size(), [&](std::size_t i) -> const ImuSample& { return samples[i]; },
        [&](std::size_t i) { return movement.empty() || movement[i]; }, params, display);
}

std::vector<PredictorConfig> defaultPredictorSet() {
    std::vector<PredictorConfig> v;
    for (PredictorKind k : {PredictorKind::kNone, PredictorKind::kConstantVelocity,
                            PredictorKind::kConstantAcceleration, PredictorKind::kAdaptive}) {
        PredictionParams p;
        p.kind = k;
        v.push_back({predictorName(k), p});
    }
    return v;
}

std::vector<bool> stillMask(const OrientationTrack& track, double rest_speed_rad_s, double rest_window_s) {
    const auto& s = track.samples;
    const std::size_t n = s.size();
    std::vector<bool> still(n, false);
    const double half = 0.5 * rest_window_s;
    // Time of the last and of the next moving sample seen from each index.
    std::vector<double> last_moving(n), next_moving(n);
    double lm = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
        if (s.omega_head[i].norm() >= rest_speed_rad_s) lm = s.t_s[i];
        last_moving[i] = lm;
    }
    double nm = std::numeric_limits<double>::infinity();
    for (std::size_t k = n; k-- > 0;) {
        if (s.omega_head[k].norm() >= rest_speed_rad_s) nm = s.t_s[k];
        next_moving[k] = nm;
    }
    for (std::size_t i = 0; i < n; ++i) {
        still[i] = s.t_s[i] - last_moving[i] > half && next_moving[i] - s.t_s[i] > half;
    }
    return still;
}

PredictionEvaluator::PredictionEvaluator(std::vector<PredictorConfig> predictors, PredictionEvalParams params,
                                         double tail_margin, std::vector<std::uint32_t> floors)
    : predictors_(std::move(predictors)),
      params_(std::move(params)),
      tail_margin_(tail_margin > 0.0 && tail_margin < 1.0 ? tail_margin : 0.0),
      fixed_floors_(!floors.empty()),
      acc_(predictors_.size() * params_.horizons_s.size()),
      is_none_(predictors_.size()) {
    for (std::size_t k = 0; k < predictors_.size(); ++k) {
        is_none_[k] = predictors_[k].params.kind == PredictorKind::kNone;
    }
    for (std::size_t q = 0; q < acc_.size(); ++q) {
        if (fixed_floors_) {
            acc_[q].floor = q < floors.size() ? floors[q] : 0;
        } else if (tail_margin_ > 0.0) {
            acc_[q].hist.assign(std::size_t{1} << (32 - kBinShift), 0);
        }
    }
}

void PredictionEvaluator::reserve(std::size_t samples) {
    if (tail_margin_ > 0.0 || fixed_floors_) return;
    for (Accum& a : acc_) a.errors_deg.reserve(samples);
}

inline void PredictionEvaluator::push(Accum& a, double e) {
    const float f = static_cast<float>(e);
    ++a.count;
    a.sum_deg += e;
    a.worst_deg = std::max(a.worst_deg, e);
    const std::uint32_t key = orderKey(f);
    if (!a.hist.empty()) ++a.hist[key >> kBinShift];
    if (key < a.floor) {
        ++a.below;
        return;
    }
    a.errors_deg.push_back(f);
}

void PredictionEvaluator::raiseFloors() {
    for (Accum& a : acc_) {
        if (a.count == 0) continue;
        const std::uint32_t floor =
            floorOfRank(a.hist, static_cast<std::uint64_t>(tail_margin_ * static_cast<double>(a.count)));
        if (floor <= a.floor) continue;
        a.floor = floor;
        const auto kept =
            std::remove_if(a.errors_deg.begin(), a.errors_deg.end(), [floor](float f) { return orderKey(f) < floor; });
        a.below += static_cast<long>(a.errors_deg.end() - kept);
        a.errors_deg.erase(kept, a.errors_deg.end());
    }
}

bool PredictionEvaluator::exact() const {
    for (const Accum& a : acc_) {
        if (a.count > 0 && static_cast<std::size_t>(a.below) > p99Index(a.count)) return false;
    }
    return true;
}

std::vector<std::uint32_t> PredictionEvaluator::p99Floors() const {
    std::vector<std::uint32_t> out;
    for (const Accum& a : acc_) {
        std::uint32_t floor = 0;  // keep all: no histogram, or nothing scored
        if (!a.hist.empty() && a.count > 0) floor = floorOfRank(a.hist, p99Index(a.count));
        out.push_back(floor);
    }
    return out;
}

void PredictionEvaluator::add(const OrientationTrack& track) {
    const std::size_t np = predictors_.size();
    const std::size_t nh = params_.horizons_s.size();
    const PredictionEvalParams& params = params_;
    if (track.samples.size() < 2) return;
    std::vector<Predictor> pred;
    const auto& s = track.samples;
    const std::vector<bool> still = stillMask(track, params.rest_speed_rad_s, params.rest_window_s);
    for (const PredictorConfig& c : predictors_) pred.emplace_back(c.params);
    std::vector<TruthCursor> cursor(nh);
    const double t_end = s.t_s.back();
    const double t_score = s.t_s.front() + params.skip_start_s;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const OrientationSample now = s[i];
        for (std::size_t k = 0; k < np; ++k) {
            if (!is_none_[k]) pred[k].addSample(now.t_s, now.omega_head);
        }
        if (now.t_s < t_score) continue;
        const bool scored = !params.movement_only || now.movement;
        const bool is_still = still[i];
        if (!scored && !is_still) continue;
        const Eigen::Quaterniond now_inv = now.world_from_head.conjugate();
        for (std::size_t h = 0; h < nh; ++h) {
            const double horizon = params.horizons_s[h];
            const double target = now.t_s + horizon;
            if (target > t_end) continue;
            // The truth seen from the current estimate: predictions are now * exp(r), so the error is the
            // angle between exp(r) and d, and the jitter (prediction vs no prediction) is |r|.
            // Both are unit quaternions, so d is one to rounding (no renormalisation).
            Eigen::Quaterniond d = Eigen::Quaterniond::Identity();
            if (scored) d = now_inv * cursor[h].at(s, target);
            // The error of "none" (r = 0) is the angle of d, computed once for all such predictors.
            const double e_none = scored ? angleOfSinHalf(d.vec().squaredNorm(), std::abs(d.w())) * kRadToDeg : 0.0;
            for (std::size_t k = 0; k < np; ++k) {
                Accum& a = acc_[k * nh + h];
                if (is_none_[k]) {
                    if (scored) push(a, e_none);
                    if (is_still) ++a.rest;  // adds no jitter
                    continue;
                }
                const Eigen::Vector3d r = pred[k].predictedRotation(horizon);
                if (scored) push(a, angleExpTo(r, d) * kRadToDeg);
                if (is_still) {
                    const double j = std::min(r.norm(), kPi) * kRadToDeg;
                    a.jitter_sq_sum += j * j;
                    ++a.rest;
                }
            }
        }
    }
    if (tail_margin_ > 0.0) raiseFloors();
}

std::vector<PredictionResult> PredictionEvaluator::results() {
    const std::size_t np = predictors_.size();
    const std::size_t nh = params_.horizons_s.size();
    std::vector<PredictionResult> out;
    for (std::size_t k = 0; k < np; ++k) {
        for (std::size_t h = 0; h < nh; ++h) {
            Accum& a = acc_[k * nh + h];
            PredictionResult r;
            r.predictor = predictors_[k].name;
            r.horizon_s = params_.horizons_s[h];
            r.count = a.count;
            r.rest_count = a.rest;
            if (r.count > 0) {
                r.mean_deg = a.sum_deg / static_cast<double>(r.count);
                r.worst_deg = a.worst_deg;
                // 99th percentile: the value with 99 % of the errors at or below it (nearest rank). The errors
                // below the floor are all smaller than those kept.
                const std::size_t below = static_cast<std::size_t>(a.below);
                const std::size_t idx = p99Index(r.count);
                if (idx >= below && idx - below < a.errors_deg.size()) {
                    const auto nth = a.errors_deg.begin() + static_cast<long>(idx - below);
                    std::nth_element(a.errors_deg.begin(), nth, a.errors_deg.end());
                    r.p99_deg = *nth;
                } else {
                    r.p99_deg = std::numeric_limits<double>::quiet_NaN();  // not exact(): run again with p99Floors()
                }
            }
            if (a.rest > 0) r.rest_jitter_deg = std::sqrt(a.jitter_sq_sum / static_cast<double>(a.rest));
            out.push_back(r);
        }
    }
    return out;
}

std::vector<PredictionResult> evaluatePrediction(const std::vector<const OrientationTrack*>& tracks,
                                                 const std::vector<PredictorConfig>& predictors,
                                                 const PredictionEvalParams& params) {
    PredictionEvaluator ev(predictors, params);
    std::size_t total = 0;
    for (const OrientationTrack* t : tracks) total += t ? t->samples.size() : 0;
    ev.reserve(total);
    for (const OrientationTrack* t : tracks) {
        if (t) ev.add(*t);
    }
    return ev.results();
}

PredictionSeries predictionErrorSeries(const OrientationTrack& track, const std::vector<PredictorConfig>& predictors,
                                       double horizon_s) {
    PredictionSeries ser;
    const auto& s = track.samples;
    ser.t_s.reserve(s.size());
    ser.error_deg.assign(predictors.size(), {});
    for (auto& e : ser.error_deg) e.reserve(s.size());
    if (s.size() < 2) return ser;
    std::vector<Predictor> pred;
    for (const PredictorConfig& c : predictors) pred.emplace_back(c.params);
    TruthCursor cursor;
    const double t_end = s.t_s.back();
    for (std::size_t i = 0; i < s.size(); ++i) {
        const OrientationSample now = s[i];
        for (Predictor& p : pred) p.addSample(now.t_s, now.omega_head);
        ser.t_s.push_back(now.t_s);
        const double target = now.t_s + horizon_s;
        const bool ok = target <= t_end;
        Eigen::Quaterniond truth = Eigen::Quaterniond::Identity();
        if (ok) truth = cursor.at(s, target);
        for (std::size_t k = 0; k < pred.size(); ++k) {
            ser.error_deg[k].push_back(
                ok ? static_cast<float>(angleUnit(pred[k].predict(now.world_from_head, horizon_s), truth) * kRadToDeg)
                   : std::numeric_limits<float>::quiet_NaN());
        }
    }
    return ser;
}

}  // namespace riftlab::tracker::eval
