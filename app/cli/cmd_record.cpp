// riftlab record --seconds S [--part-seconds P] --out FILE [--raw [--raw-out FILE]] [--source
// device|emulator[:SCENARIO]|raw:FILE]: records DK1 samples in the riftlab log format (streaming ImuLogWriter); --raw
// also writes every raw input report with its host arrival time (tracker/hid/raw_log.hpp), which --source raw:FILE
// replays through the decoder. Only measured samples are written (averaged slots as their per-tick means); lost ticks
// show as gaps in t.
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/record.hpp"

namespace riftlab::app {

void addRecordCommand(CLI::App& app, CommandContext& ctx) {
    auto o = std::make_shared<RecordOptions>();
    CLI::App* sub = app.add_subcommand("record", "Record DK1 samples to a riftlab log (--raw: also the raw reports)");
    // A take over --part-seconds (at most an hour: a log the reader takes, 2 GiB at the longest lines) is written
    // as parts.
    sub->add_option("--seconds", o->seconds,
                    "how long to record, s (at most 1e6; a take over --part-seconds is written as parts)")
        ->required()
        ->check(finiteNumber(0.0, 1e6, true, "in (0, 1e6] s"));
    sub->add_option("--part-seconds", o->part_seconds,
                    "longest part of a take, s (default 3600, at most 3600): a longer take is written as "
                    "OUT.001.csv, OUT.002.csv, ... (and OUT.001.csv.raw, ... with --raw), each a log of its own")
        ->check(finiteNumber(1.0, 3600.0, false, "in [1, 3600] s"));
    sub->add_option("--out", o->out, "log file to write (riftlab CSV)")->required();
    sub->add_flag("--raw", o->raw, "also record the raw input reports with their host arrival times");
    sub->add_option("--raw-out", o->raw_out, "file for --raw (default: OUT.raw)");
    sub->add_option("--source", o->source,
                    "device (default), emulator[:SCENARIO] (stepped, faster than real time) "
                    "or raw:FILE (replay raw reports through the decoder)");
    sub->callback([&ctx, o] {
        if (ctx.parse_only) return;
        ctx.exit_code = runRecord(*o);
    });
}

}  // namespace riftlab::app
