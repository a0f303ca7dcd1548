// The reader before the block reader (commit b28426b): the reference of test_imu_log_reference.cpp, nothing else.
#pragma once

#include <string>
#include <string_view>

#include "tracker/log/log_reader.hpp"

namespace riftlab::tracker::log::reference {

Expected<ImuLog> readImuLogFromMemory(std::string_view bytes, const std::string& name);

}  // namespace riftlab::tracker::log::reference

namespace riftlab::tracker::log::reference {

// Empty when a and b are the same to the last bit (every field of every record, names, units, metadata, counts);
// otherwise where they first differ.
std::string firstDifference(const ImuLog& a, const ImuLog& b);

// The same for two read results: both fail with the same code and message, or both succeed with the same log.
std::string firstDifference(const Expected<ImuLog>& a, const Expected<ImuLog>& b);

}  // namespace riftlab::tracker::log::reference
