// The eval commands' one way of reading their logs: each file through readCheckedLogColumns
// (app/sources/replay_source.hpp: the reader's errors, then the plausibility checks of the samples) into the column
// form (tracker::log::ImuLogColumns: no per-sample objects), on worker threads a file or two ahead of the
// evaluation, which takes them in file order (OrderedPrefetch: the same results and the same first error as reading
// the files one by one). A file's text is parsed in two parts on two threads only when one file is read at a time
// (one thread or one file) and nothing else needs the cores meanwhile: otherwise the files, or the evaluation, already
// keep the cores busy and the split only adds work and memory (the tail's columns on a thread of its own).
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "app/eval/parallel_eval.hpp"
#include "app/sources/replay_source.hpp"
#include "base/expected.hpp"
#include "tracker/log/log_reader.hpp"

namespace riftlab::app {

// Logs read and then turned into T by then(log, path) (on the worker thread: filtering or scoring a log there
// overlaps with the evaluation, and the log is freed there); threads = 0: one per core. evaluation_on_cores: the
// caller's evaluation of one file runs on every core while the next is read (eval prediction): then only a single
// file is parsed in two parts.
template <class T>
std::unique_ptr<OrderedPrefetch<T>> readLogs(
    const std::vector<std::string>& files,
    std::function<Expected<T>(tracker::log::ImuLogColumns log, const std::string& path)> then, unsigned threads = 0,
    std::size_t ahead = 2, bool evaluation_on_cores = false) {
    const bool split = files.size() == 1 || (threads == 1 && !evaluation_on_cores);
    const std::size_t split_min_bytes =
        split ? tracker::log::kSplitParseMinBytes : std::numeric_limits<std::size_t>::max();
    auto job = [then = std::move(then), split_min_bytes](const std::string& path) -> Expected<T> {
        auto log = readCheckedLogColumns(path, split_min_bytes);
        if (!log) return log.error();
        return then(std::move(*log), path);
    };
    return std::make_unique<OrderedPrefetch<T>>(files, std::move(job), threads, ahead);
}

// The logs themselves.
inline std::unique_ptr<OrderedPrefetch<tracker::log::ImuLogColumns>> readLogs(const std::vector<std::string>& files,
                                                                              unsigned threads = 0) {
    return readLogs<tracker::log::ImuLogColumns>(
        files,
        [](tracker::log::ImuLogColumns log, const std::string&) -> Expected<tracker::log::ImuLogColumns> {
            return log;
        },
        threads);
}

}  // namespace riftlab::app
