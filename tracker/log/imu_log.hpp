// IMU logs: the riftlab CSV format (docs/log-format.md) and the BROAD recordings (.csv.gz), read into one model.
// Units as in ImuSample (SI; mag in the file's unit). Ground truth, where present, is world_from_imu in the frame
// named by ImuLog::gt_frame.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "tracker/expected.hpp"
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
};

// Reads a riftlab CSV or a BROAD file (plain or gzip, detected from the content). Errors name the file, line and
// column: missing column, non-numeric value, time going backwards, truncated gzip.
Expected<ImuLog> readImuLog(const std::string& path);

// Writes the whole log in the riftlab CSV format.
Expected<void> writeImuLog(const std::string& path, const ImuLog& log);

}  // namespace riftlab::tracker::log
