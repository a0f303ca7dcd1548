// Writing IMU logs in the riftlab CSV format (docs/log-format.md): whole logs, or one record per line as they come.
#pragma once

#include <cstdio>
#include <string>

#include "base/expected.hpp"
#include "tracker/log/imu_log.hpp"

namespace riftlab::tracker::log {

// Writes the whole log in the riftlab CSV format (through ImuLogWriter).
Expected<void> writeImuLog(const std::string& path, const ImuLog& log);

// Streaming writer of the riftlab CSV format: every append() writes one complete line and flushes it, so after a
// kill the file is readable up to the last completed line (the reader drops a truncated last line). Numbers are
// written in the shortest form that reads back to the same double. Not thread-safe; one writer per file.
class ImuLogWriter {
public:
    ImuLogWriter() = default;
    ~ImuLogWriter();
    ImuLogWriter(const ImuLogWriter&) = delete;
    ImuLogWriter& operator=(const ImuLogWriter&) = delete;
    ImuLogWriter(ImuLogWriter&& other) noexcept;
    ImuLogWriter& operator=(ImuLogWriter&& other) noexcept;

    // Creates (truncates) the file and writes the metadata line and the header. Fails with kIo/kNotFound when the
    // file cannot be created, kInvalidArgument when already open.
    Expected<void> open(const std::string& path, const std::string& mag_unit = "gauss",
                        GroundTruthFrame gt_frame = GroundTruthFrame::kWorld);
    // The same into an open descriptor (the app's StreamOutput, app/common/atomic_file.hpp): the writer works on its
    // own dup() of `fd`; `name` is the path its messages give.
    Expected<void> open(int fd, const std::string& name, const std::string& mag_unit = "gauss",
                        GroundTruthFrame gt_frame = GroundTruthFrame::kWorld);
    // Writes one record as one line and flushes. kIo on a write failure, kInvalidArgument when not open.
    Expected<void> append(const LogRecord& record);
    // Flushes and closes; safe to call twice. kIo when the final flush fails.
    Expected<void> close();
    bool isOpen() const { return file_ != nullptr; }
    long recordsWritten() const { return records_; }

private:
    Expected<void> start(std::FILE* file, const std::string& path, const std::string& mag_unit,
                         GroundTruthFrame gt_frame);
    std::FILE* file_ = nullptr;
    std::string path_;
    std::string line_;  // reused buffer
    long records_ = 0;
};

}  // namespace riftlab::tracker::log
