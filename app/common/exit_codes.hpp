// The exit codes of every riftlab command: 0 success, 1 runtime failure, 2 usage or configuration error.
#pragma once

namespace riftlab::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

}  // namespace riftlab::app
