// Cutting a log in time, on its columns in memory (what `riftlab eval orientation --start-before-movement` does to
// each log: accuracy without the rest a recording starts with).
#pragma once

#include <cstddef>

#include "base/expected.hpp"
#include "tracker/log/imu_log.hpp"

namespace riftlab::tracker::log {

// Keeps the samples from the last one at or before t_m - lead_s, where t_m is the time of the first sample with
// movement = 1 (so at least lead_s of the log is kept before the movement), and re-zeroes the time: every t_s
// shifted by the same amount, the first kept sample at t_s = 0 (host_t_s, another clock, is kept as it is). A lead
// reaching before the first sample keeps the whole log (re-zeroed). Returns the index of the first kept sample in the
// log as it was. Errors (kInvalidArgument), the log unchanged: no movement column (the log does not say where movement
// starts), no movement sample, lead_s negative or not finite.
Expected<std::size_t> startBeforeFirstMovement(ImuLogColumns& log, double lead_s);

}  // namespace riftlab::tracker::log
