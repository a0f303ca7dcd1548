// `riftlab eval position FILE...`: position from the IMU alone (paper sec. 8, Fig. 11) on simulated logs: plain
// double integration versus the seated kinematic (torso) model, errors against the logged ground truth.
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/eval_position.hpp"

namespace riftlab::app {

void addEvalPositionCommand(CLI::App& evalcmd, CommandContext& ctx) {
    auto o = std::make_shared<EvalPositionOptions>();
    CLI::App* sub = evalcmd.add_subcommand(
        "position", "Position error of double integration vs the kinematic torso model (Fig. 11), simulated logs");
    sub->add_option("files", o->files, "Logs with gt_px/gt_py/gt_pz columns (riftlab sim)")->required();
    sub->add_flag("--json", o->json, "Print one JSON object instead of the table");
    sub->add_option("--out", o->out, "Folder for the error series (CSV) and the Fig. 11 plots (PNG)")
        ->capture_default_str();
    sub->add_flag("--no-files", o->no_files, "Write no CSV/PNG files");
    sub->add_option("--config", o->config_path,
                    "Config file: its fusion.*, mag_calibration.*, torso.* and neck.* "
                    "parameters, before --set")
        ->type_name("FILE");
    sub->add_option("--set", o->sets, "KEY=VALUE on top (fusion.*, mag_calibration.*, torso.*, neck.*; repeatable)");
    sub->add_flag("--force", o->force, "Replace the files of an existing, non-empty --out folder");
    sub->callback([o, &ctx] {
        if (ctx.parse_only) return;
        o->identity = ctx.identity;
        ctx.exit_code = runEvalPosition(*o);
    });
}

}  // namespace riftlab::app
