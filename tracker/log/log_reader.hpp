// Reading IMU logs from files or bytes in memory (the IO edge of tracker/log): plain or gzip text, inflated with
// libdeflate or zlib, parsed by ImuLogParser (log_parser.hpp), in two parts on two threads for large texts.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <memory_resource>
#include <string>
#include <string_view>

#include "base/expected.hpp"
#include "tracker/log/imu_log.hpp"

namespace riftlab::tracker::log {

// Reads a riftlab CSV or a BROAD file (plain or gzip, detected from the content). Errors name the file, line and
// column: missing column, non-numeric value, non-finite sensor value, wrong field count, time going backwards,
// truncated or corrupt gzip, empty file. Never crashes on any input.
// Texts (plain or inflated) of at least split_parse_min_bytes are parsed in two parts on two threads, with the same
// results and errors as one part (docs/log-format.md, "Reader"); callers that already read
// several files at once (one per core) may pass a larger threshold (std::size_t(-1): never), tests a smaller one.
inline constexpr std::size_t kSplitParseMinBytes = std::size_t{1} << 20;
Expected<ImuLog> readImuLog(const std::string& path, std::size_t split_parse_min_bytes = kSplitParseMinBytes);

// The same from bytes already in memory (plain text or gzip); `name` is used in error messages and as ImuLog::name.
Expected<ImuLog> readImuLogFromMemory(std::string_view bytes, const std::string& name,
                                      std::size_t split_parse_min_bytes = kSplitParseMinBytes);

// The same logs as columns: the same errors, the same values to the last bit (docs/log-format.md, "Reader").
Expected<ImuLogColumns> readImuLogColumns(const std::string& path,
                                          std::size_t split_parse_min_bytes = kSplitParseMinBytes);
Expected<ImuLogColumns> readImuLogColumnsFromMemory(std::string_view bytes, const std::string& name,
                                                    std::size_t split_parse_min_bytes = kSplitParseMinBytes);

// Inflated text in a hugePageBlock.
struct InflatedText {
    std::shared_ptr<std::pmr::memory_resource> memory;
    char* data = nullptr;
    std::size_t size = 0;
    std::string_view view() const { return {data, size}; }
};

// Inflates gzip bytes (concatenated members too) as the readers do: libdeflate on whole members, zlib where
// libdeflate refuses the input (then the errors are zlib's). Errors as the readers report them: corrupt or truncated
// gzip, content over 2 GiB.
Expected<InflatedText> inflateGzip(std::string_view gzip, const std::string& name);

// A memory block of `bytes` in 2 MiB pages where the system gives them (aligned, advised; one page fault per 2 MiB
// instead of per 4 KiB, which is most of the cost of filling fresh buffers of many MB on a virtual machine), handing
// out its memory in order and taking nothing back until it is destroyed; requests beyond it go to the heap. The
// readers' large buffers (inflated text, columns) live in such blocks.
std::shared_ptr<std::pmr::memory_resource> hugePageBlock(std::size_t bytes);

// zlib alone, in blocks of 256 KiB handed to `sink` as they come (the readers' path for what libdeflate refuses).
Expected<void> inflateGzipBlocks(std::string_view gzip, const std::string& name,
                                 const std::function<void(std::string_view)>& sink);

}  // namespace riftlab::tracker::log
