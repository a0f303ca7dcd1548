// riftlab record --seconds S --out FILE [--raw [--raw-out FILE]] [--source device|emulator[:SCENARIO]|raw:FILE]:
// records DK1 samples in the riftlab log format (streaming ImuLogWriter); --raw also writes every raw input report
// with its host arrival time (tracker/hid/raw_log.hpp), which --source raw:FILE replays through the decoder.
// Only measured samples are written (averaged slots as their per-tick means); lost ticks show as gaps in t.
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/record.hpp"

namespace riftlab::app {

void addRecordCommand(CLI::App& app, CommandContext& ctx) {
    auto o = std::make_shared<RecordOptions>();
    CLI::App* sub = app.add_subcommand("record", "Record DK1 samples to a riftlab log (--raw: also the raw reports)");
    // At most an hour: a log the reader takes (2 GiB at the longest lines; issue 27 item 8). Longer takes: record
    // several.
    sub->add_option("--seconds", o->seconds, "how long to record, s (at most 3600; record longer takes as several)")
        ->required()
        ->check(finiteNumber(0.0, 3600.0, true, "in (0, 3600] s (longer: record several takes)"));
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
