#include "app/eval/parallel_eval.hpp"

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <future>
#include <mutex>
#include <thread>

namespace riftlab::app {

void returnFreedBuffers() {
    static std::once_flag once;
    std::call_once(once, [] { mallopt(M_MMAP_THRESHOLD, 1 << 20); });  // a fixed threshold: no dynamic raising
}

tracker::eval::OrientationTrack filterLog(tracker::log::ImuLogColumns log, const tracker::FusionParams& params) {
    return tracker::eval::runFilterOver(
        log.name, log.size(), [&](std::size_t i) { return log.sample(i); },
        [&](std::size_t i) { return log.movementAt(i); }, params);
}

ParallelPredictionEvaluator::ParallelPredictionEvaluator(const std::vector<tracker::eval::PredictorConfig>& predictors,
                                                         const tracker::eval::PredictionEvalParams& params,
                                                         double tail_margin, const std::vector<std::uint32_t>& floors,
                                                         unsigned threads)
    : np_(predictors.size()), nh_(params.horizons_s.size()) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t groups = std::max<std::size_t>(1, std::min<std::size_t>(threads, np_));
    for (std::size_t g = 0; g < groups; ++g) {
        std::vector<tracker::eval::PredictorConfig> members;
        std::vector<std::uint32_t> member_floors;
        for (std::size_t k = g; k < np_; k += groups) {
            members.push_back(predictors[k]);
            for (std::size_t h = 0; h < nh_ && !floors.empty(); ++h) {
                member_floors.push_back(k * nh_ + h < floors.size() ? floors[k * nh_ + h] : 0);
            }
        }
        groups_.emplace_back(std::move(members), params, tail_margin, std::move(member_floors));
    }
}

void ParallelPredictionEvaluator::add(const tracker::eval::OrientationTrack& track) {
    std::vector<std::future<void>> tasks;
    for (std::size_t g = 1; g < groups_.size(); ++g) {
        tasks.push_back(std::async(std::launch::async, [this, g, &track] { groups_[g].add(track); }));
    }
    groups_[0].add(track);
    for (auto& t : tasks) t.get();
}

std::vector<tracker::eval::PredictionResult> ParallelPredictionEvaluator::results() {
    const std::size_t groups = groups_.size();
    std::vector<std::vector<tracker::eval::PredictionResult>> per_group;
    for (auto& g : groups_) per_group.push_back(g.results());
    std::vector<tracker::eval::PredictionResult> out;
    out.reserve(np_ * nh_);
    for (std::size_t k = 0; k < np_; ++k) {
        const auto& r = per_group[k % groups];
        const std::size_t first = (k / groups) * nh_;
        for (std::size_t h = 0; h < nh_ && first + h < r.size(); ++h) out.push_back(r[first + h]);
    }
    return out;
}

bool ParallelPredictionEvaluator::exact() const {
    return std::all_of(groups_.begin(), groups_.end(), [](const auto& g) { return g.exact(); });
}

std::vector<std::uint32_t> ParallelPredictionEvaluator::p99Floors() const {
    const std::size_t groups = groups_.size();
    std::vector<std::vector<std::uint32_t>> per_group;
    for (const auto& g : groups_) per_group.push_back(g.p99Floors());
    std::vector<std::uint32_t> out;
    for (std::size_t k = 0; k < np_; ++k) {
        const auto& f = per_group[k % groups];
        const std::size_t first = (k / groups) * nh_;
        for (std::size_t h = 0; h < nh_; ++h) out.push_back(first + h < f.size() ? f[first + h] : 0);
    }
    return out;
}

std::vector<tracker::eval::PredictionResult> evaluatePredictionParallel(
    const std::vector<const tracker::eval::OrientationTrack*>& tracks,
    const std::vector<tracker::eval::PredictorConfig>& predictors, const tracker::eval::PredictionEvalParams& params,
    unsigned threads, std::size_t error_budget_bytes) {
    using tracker::eval::PredictionResult;
    using tracker::eval::PredictorConfig;
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t groups = std::min<std::size_t>(threads, predictors.size());
    if (groups <= 1) return tracker::eval::evaluatePrediction(tracks, predictors, params);
    const std::size_t nh = params.horizons_s.size();

    // evaluatePrediction keeps every scored error (a float) per predictor and horizon. Where that would pass the
    // budget at once, the predictors run one at a time on each thread instead of in `threads` groups: the truth is
    // interpolated once per predictor rather than once per group, and the memory is bounded.
    std::size_t samples = 0;
    for (const auto* t : tracks) samples += t ? t->samples.size() : 0;
    if (predictors.size() > groups && samples * predictors.size() * nh * sizeof(float) > error_budget_bytes) {
        std::vector<std::vector<PredictionResult>> per_predictor(predictors.size());
        std::atomic<std::size_t> next{0};
        auto work = [&] {
            for (std::size_t k; (k = next.fetch_add(1)) < predictors.size();) {
                per_predictor[k] = tracker::eval::evaluatePrediction(tracks, {predictors[k]}, params);
            }
        };
        std::vector<std::future<void>> helpers;
        for (std::size_t g = 1; g < groups; ++g) helpers.push_back(std::async(std::launch::async, work));
        work();
        for (auto& h : helpers) h.get();
        std::vector<PredictionResult> out;
        out.reserve(predictors.size() * nh);
        for (const auto& r : per_predictor) out.insert(out.end(), r.begin(), r.end());
        return out;
    }

    // Predictor k goes to group k % groups: the costly methods (acceleration, adaptive) land in different groups.
    std::vector<std::vector<PredictorConfig>> members(groups);
    for (std::size_t k = 0; k < predictors.size(); ++k) members[k % groups].push_back(predictors[k]);
    std::vector<std::future<std::vector<PredictionResult>>> tasks;
    for (std::size_t g = 1; g < groups; ++g) {
        tasks.push_back(std::async(std::launch::async, [&tracks, &params, &m = members[g]] {
            return tracker::eval::evaluatePrediction(tracks, m, params);
        }));
    }
    std::vector<std::vector<PredictionResult>> per_group(groups);
    per_group[0] = tracker::eval::evaluatePrediction(tracks, members[0], params);
    for (std::size_t g = 1; g < groups; ++g) per_group[g] = tasks[g - 1].get();

    // Back to the single call's order: predictor k's horizons are block k / groups of its group.
    std::vector<PredictionResult> out;
    out.reserve(predictors.size() * nh);
    for (std::size_t k = 0; k < predictors.size(); ++k) {
        const auto& r = per_group[k % groups];
        const std::size_t first = (k / groups) * nh;
        for (std::size_t h = 0; h < nh && first + h < r.size(); ++h) out.push_back(r[first + h]);
    }
    return out;
}

}  // namespace riftlab::app
