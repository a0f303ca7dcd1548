#include "tracker/log/imu_log.hpp"

namespace riftlab::tracker::log {

Expected<ImuLog> readImuLog(const std::string& path) {
    return makeError(ErrorCode::kUnsupported, "reading logs is not built yet: " + path);
}

Expected<void> writeImuLog(const std::string& path, const ImuLog&) {
    return makeError(ErrorCode::kUnsupported, "writing logs is not built yet: " + path);
}

}  // namespace riftlab::tracker::log
