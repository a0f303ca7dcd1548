// Multi-file evaluations on every core (threads live here in the app, never in tracker/):
// - OrderedPrefetch reads (or reads and filters) the files on worker threads ahead of the evaluation, which takes
//   the results in file order, with at most `ahead` files read and not yet taken, so memory stays bounded;
// - evaluatePredictionParallel splits tracker::eval::evaluatePrediction (pure) by predictors.
#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "base/expected.hpp"
#include "tracker/eval/prediction_eval.hpp"
#include "tracker/log/imu_log.hpp"

namespace riftlab::app {

// Same results, in the same order (predictors outer, horizons inner), as one evaluatePrediction call.
// threads = 0: one per hardware thread. Predictors in a group share the truth interpolation, so groups are
// as few as the threads allow, unless the pooled errors of all predictors and horizons (one float each) would pass
// error_budget_bytes (eval prediction over many files): then each thread takes one predictor at a time, which bounds
// the memory to `threads` predictors' errors.
std::vector<tracker::eval::PredictionResult> evaluatePredictionParallel(
    const std::vector<const tracker::eval::OrientationTrack*>& tracks,
    const std::vector<tracker::eval::PredictorConfig>& predictors, const tracker::eval::PredictionEvalParams& params,
    unsigned threads = 0, std::size_t error_budget_bytes = std::size_t{32} << 20);

// PredictionEvaluator (tracks fed one at a time, in order) with the predictors split in groups over the cores as
// evaluatePredictionParallel does: each add() evaluates the groups at once. The results, exact() and p99Floors() are
// those of one PredictionEvaluator over all predictors (floors in its order: predictors outer, horizons inner).
class ParallelPredictionEvaluator {
public:
    ParallelPredictionEvaluator(const std::vector<tracker::eval::PredictorConfig>& predictors,
                                const tracker::eval::PredictionEvalParams& params, double tail_margin = 0.0,
                                const std::vector<std::uint32_t>& floors = {}, unsigned threads = 0);
    void add(const tracker::eval::OrientationTrack& track);
    std::vector<tracker::eval::PredictionResult> results();
    bool exact() const;
    std::vector<std::uint32_t> p99Floors() const;

private:
    std::size_t np_ = 0;
    std::size_t nh_ = 0;
    std::vector<tracker::eval::PredictionEvaluator> groups_;  // predictor k in group k % groups, at k / groups
};

// The filter's track of a log (eval prediction's input): its samples and movement flags through
// tracker::eval::runFilterOver, read from the columns in place (no copy of the samples). Takes the log by value: its
// columns are freed on return.
tracker::eval::OrientationTrack filterLog(tracker::log::ImuLogColumns log, const tracker::FusionParams& params);

// Makes the C library hand large freed buffers (1 MiB and up) straight back to the system instead of keeping them for
// later in a worker thread's heap: with files read on several threads, what is resident is then what is in use.
// Process-wide; OrderedPrefetch calls it.
void returnFreedBuffers();

// Runs job(path) for every path on `threads` worker threads (0: one per hardware thread) while the caller takes the
// results with next(), in the order of `paths`: the same results, and the same first error, as calling job on each
// path in turn. A job starts only while fewer than `ahead` results wait beyond those taken. An exception in a job
// becomes that file's error. The destructor lets running jobs finish and starts no more.
template <class T>
class OrderedPrefetch {
public:
    using Job = std::function<Expected<T>(const std::string& path)>;

    OrderedPrefetch(std::vector<std::string> paths, Job job, unsigned threads = 0, std::size_t ahead = 2)
        : paths_(std::move(paths)),
          job_(std::move(job)),
          results_(paths_.size()),
          ahead_(std::max<std::size_t>(1, ahead)) {
        returnFreedBuffers();
        if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
        threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, paths_.size())));
        for (unsigned k = 0; k < threads; ++k) workers_.emplace_back([this] { work(); });
    }
    ~OrderedPrefetch() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        cv_.notify_all();
        for (std::thread& t : workers_) t.join();
    }
    OrderedPrefetch(const OrderedPrefetch&) = delete;
    OrderedPrefetch& operator=(const OrderedPrefetch&) = delete;

    std::size_t size() const { return paths_.size(); }

    // The next path's result (blocks until it is ready); an error once every path was taken.
    Expected<T> next() {
        std::unique_lock<std::mutex> lock(mutex_);
        if (taken_ >= paths_.size()) return makeError(ErrorCode::kInternal, "OrderedPrefetch: no more files");
        cv_.wait(lock, [&] { return results_[taken_].has_value(); });
        Expected<T> r = std::move(*results_[taken_]);
        results_[taken_].reset();
        ++taken_;
        lock.unlock();
        cv_.notify_all();
        return r;
    }

private:
    void work() {
        for (;;) {
            std::size_t i = 0;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                cv_.wait(lock, [&] { return stop_ || started_ >= paths_.size() || started_ < taken_ + ahead_; });
                if (stop_ || started_ >= paths_.size()) return;
                i = started_++;
            }
            std::optional<Expected<T>> r;
            try {
                r.emplace(job_(paths_[i]));
            } catch (const std::exception& e) {
                r.emplace(makeError(ErrorCode::kInternal, paths_[i] + ": " + e.what()));
            }
            {
                std::lock_guard<std::mutex> lock(mutex_);
                results_[i] = std::move(r);
            }
            cv_.notify_all();
        }
    }

    const std::vector<std::string> paths_;
    const Job job_;
    std::vector<std::optional<Expected<T>>> results_;
    const std::size_t ahead_;
    std::size_t started_ = 0;
    std::size_t taken_ = 0;
    bool stop_ = false;
    std::mutex mutex_;
    std::condition_variable cv_;
    std::vector<std::thread> workers_;
};

}  // namespace riftlab::app
