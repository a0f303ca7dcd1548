#include "tracker/log/log_cut.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace riftlab::tracker::log {

Expected<std::size_t> startBeforeFirstMovement(ImuLogColumns& log, double lead_s) {
    if (!(lead_s >= 0.0) || !std::isfinite(lead_s)) {
        return makeError(ErrorCode::kInvalidArgument,
                         "the lead before the first movement must be a finite time >= 0 s");
    }
    if (log.movement.empty()) {
        return makeError(ErrorCode::kInvalidArgument,
                         "no movement column: the log does not say where the movement starts");
    }
    const auto first_move =
        std::find_if(log.movement.begin(), log.movement.end(), [](std::uint8_t m) { return m != 0; });
    if (first_move == log.movement.end()) {
        return makeError(ErrorCode::kInvalidArgument, "no movement sample (movement is 0 throughout)");
    }
    const double t_start = log.t_s[static_cast<std::size_t>(first_move - log.movement.begin())] - lead_s;
    // The last sample at or before t_start (time never goes back in a log), or the first one.
    const auto after = std::upper_bound(log.t_s.begin(), log.t_s.end(), t_start);
    const std::size_t first = after == log.t_s.begin() ? 0 : static_cast<std::size_t>(after - log.t_s.begin()) - 1;
    auto cut = [first](auto& column) {
        if (!column.empty()) column.erase(column.begin(), column.begin() + static_cast<std::ptrdiff_t>(first));
    };
    cut(log.t_s);
    cut(log.gyro);
    cut(log.accel);
    cut(log.mag);
    cut(log.mag_valid);
    cut(log.temperature_c);
    cut(log.host_t_s);
    cut(log.gt_q);
    cut(log.gt_p);
    cut(log.movement);
    const double t0 = log.t_s.front();
    for (double& t : log.t_s) t -= t0;
    return first;
}

}  // namespace riftlab::tracker::log
