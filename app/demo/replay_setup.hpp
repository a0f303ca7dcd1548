// The demo's replay mode at start: the log loaded into the replay panel, its whole-log prediction evaluation printed,
// and with --replay-bench N the horizon moved over N values (10 to 100 ms), the log re-evaluated for each, and the
// times printed (replay: ..., replay_eval_s_median=, replay_eval_s_max=): what moving the horizon slider costs.
#pragma once

#include <string>

#include "app/config/config.hpp"
#include "base/expected.hpp"

namespace riftlab::app::ui {
class ReplayPanel;
}

namespace riftlab::app::demo {

// Errors: the log cannot be read or evaluated (the message says which).
Expected<void> loadReplay(ui::ReplayPanel& replay, const std::string& path, const AppConfig& config, int bench_steps);

}  // namespace riftlab::app::demo
