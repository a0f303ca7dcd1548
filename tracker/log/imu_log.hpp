// The IMU log model: what a riftlab CSV file (docs/log-format.md) or a BROAD recording (.csv.gz) holds, as records
// (ImuLog) or as columns (ImuLogColumns). Units as in ImuSample (SI; mag in the file's unit). Ground truth, where
// present, is world_from_imu in the frame named by ImuLog::gt_frame. Text in: log_parser.hpp (pure) and
// log_reader.hpp (files, gzip); text out: log_writer.hpp.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <memory_resource>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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

// The riftlab CSV columns in the order ImuLogWriter writes them (docs/log-format.md).
inline constexpr std::array<const char*, 21> kRiftlabCsvColumns = {
    "t_s",   "gyro_x", "gyro_y", "gyro_z",        "accel_x",   "accel_y",  "accel_z",
    "mag_x", "mag_y",  "mag_z",  "temperature_c", "mag_valid", "host_t_s", "gt_qw",
    "gt_qx", "gt_qy",  "gt_qz",  "gt_px",         "gt_py",     "gt_pz",    "movement"};

// The riftlab CSV header line (no newline): kRiftlabCsvColumns joined by commas.
std::string riftlabCsvHeader();

// "world", "enu" or "none".
const char* groundTruthFrameName(GroundTruthFrame frame);

namespace detail {
std::string quoted(std::string_view s);  // 'text' for messages: control characters as ?, cut after 40
}  // namespace detail

}  // namespace riftlab::tracker::log
