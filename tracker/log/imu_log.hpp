// IMU logs: the riftlab CSV format (docs/log-format.md) and the BROAD recordings (.csv.gz), read into one model.
// Units as in ImuSample (SI; mag in the file's unit). Ground truth, where present, is world_from_imu in the frame
// named by ImuLog::gt_frame.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <memory_resource>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "tracker/imu_sample.hpp"

namespace riftlab::tracker::log {

enum class GroundTruthFrame {
    kNone,   // no ground truth in the file
    kWorld,  // riftlab's world frame (frames.hpp), e.g. simulated logs
    kEnu,    // east-north-up (BROAD): compare with enuFromWorld() * world_from_imu
};

struct LogRecord {
    ImuSample sample;
    // Ground-truth orientation (maps imu vectors to the gt frame); nullopt where the reference has a gap (NaN).
    std::optional<Eigen::Quaterniond> gt_orientation;
    std::optional<Eigen::Vector3d> gt_position_m;  // ground-truth position of the head (centre eye), m
    bool movement = true;  // BROAD's movement flag: errors are computed over movement samples only
};

struct ImuLog {
    std::string name;  // file name without folders and extensions
    GroundTruthFrame gt_frame = GroundTruthFrame::kNone;
    std::string mag_unit = "gauss";  // "gauss" (DK1, riftlab default) or "uT" (BROAD)
    std::vector<LogRecord> records;
    // Reader notes: an unterminated last line that does not parse (a writer killed mid-line) is dropped and counted
    // here instead of failing the whole file.
    int dropped_truncated_lines = 0;
    // `# key=value` metadata lines of the file, in order (mag_unit and gt_frame are also applied to the fields above).
    std::vector<std::pair<std::string, std::string>> metadata;
};

// The same log as columns (structure of arrays): one array per quantity, no per-sample objects. What a multi-file
// evaluation keeps (about 114 bytes per BROAD sample against about 200 for a LogRecord). Columns the file does not
// have are empty arrays; sample(i), record(i) and the accessors give exactly what ImuLog::records[i] holds.
// The readers place all columns in one block of `memory` (2 MiB pages where the system gives them: a few page faults
// per file instead of one per 4 KiB); a copy of a log is on the ordinary heap.
struct ImuLogColumns {
    std::shared_ptr<std::pmr::memory_resource> memory;  // the columns' block (null: the default resource); first, so
                                                        // it outlives the columns
    std::string name;
    GroundTruthFrame gt_frame = GroundTruthFrame::kNone;
    std::string mag_unit = "gauss";
    int dropped_truncated_lines = 0;
    std::vector<std::pair<std::string, std::string>> metadata;

    std::pmr::vector<double> t_s;               // s
    std::pmr::vector<Eigen::Vector3d> gyro;     // rad/s
    std::pmr::vector<Eigen::Vector3d> accel;    // m/s^2
    std::pmr::vector<Eigen::Vector3d> mag;      // mag_unit; zero where !mag_valid; empty without mag columns
    std::pmr::vector<std::uint8_t> mag_valid;   // 0/1 per sample
    std::pmr::vector<double> temperature_c;     // deg C (NaN unknown); empty without the column
    std::pmr::vector<double> host_t_s;          // s (NaN unknown); empty without the column
    std::pmr::vector<Eigen::Quaterniond> gt_q;  // ground truth, NaN coefficients in a gap; empty without gt_q columns
    std::pmr::vector<Eigen::Vector3d> gt_p;     // m, NaN in a gap; empty without gt_p columns
    std::pmr::vector<std::uint8_t> movement;    // 0/1; empty without the column (all movement)

    // Puts the (still empty) columns in `m` (null: the default resource).
    void useMemory(std::shared_ptr<std::pmr::memory_resource> m);

    std::size_t size() const { return t_s.size(); }
    ImuSample sample(std::size_t i) const;
    std::optional<Eigen::Quaterniond> gtOrientation(std::size_t i) const;
    std::optional<Eigen::Vector3d> gtPosition(std::size_t i) const;
    bool movementAt(std::size_t i) const { return movement.empty() || movement[i] != 0; }
    LogRecord record(std::size_t i) const;
    std::vector<ImuSample> samples() const;   // sample(i) for every i
    std::vector<bool> movementFlags() const;  // movementAt(i) for every i

    // A range of LogRecord values built on the fly (for templates over records such as eval::runOrientationEval).
    struct RecordIterator {
        const ImuLogColumns* log;
        std::size_t i;
        LogRecord operator*() const { return log->record(i); }
        RecordIterator& operator++() {
            ++i;
            return *this;
        }
        bool operator!=(const RecordIterator& o) const { return i != o.i; }
    };
    struct Records {
        const ImuLogColumns* log;
        std::size_t size() const { return log->size(); }
        RecordIterator begin() const { return {log, 0}; }
        RecordIterator end() const { return {log, log->size()}; }
    };
    Records records() const { return {this}; }
};

// Builds the record form (ImuLog::records) of a column log.
ImuLog toImuLog(ImuLogColumns&& columns);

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

// The riftlab CSV header line (no newline), the column order ImuLogWriter writes.
std::string riftlabCsvHeader();

// "world", "enu" or "none".
const char* groundTruthFrameName(GroundTruthFrame frame);

}  // namespace riftlab::tracker::log
