#!/usr/bin/env bash
# Issue 26's acceptance matrix for what the wearer sees: every simulated scenario (`riftlab sim --list`, read at run
# time) x seeds, random start headings (drawn from each seed), default DK1 sensor errors, plus look_around with a
# 2 s gap in the samples at 20 s (`--gap 20:2`, when `riftlab sim --help` offers it). The logs go to a temporary
# folder (removed at exit); `riftlab eval stability LOGS --json` judges the displayed orientation against the truth
# (docs/orientation.md, "Measured: riftlab eval stability"); this prints one line per run and the summary: pooled
# mean error after 30 s, the worst run's, and the 100 ms windows of apparent world motion over the bound of the true
# head speed plus 0.5 deg/s.
# It also checks on one log that eval stability's display orientation is what `riftlab demo --headless --replay`
# shows (frames.csv's q_w..q_z at pose_t_s against eval stability --csv at the same sample time).
# Usage: scripts/view-accuracy.sh [-b RIFTLAB] [-s SECONDS] [-S 'SEEDS'] [-o JSON] [-c] [-D] [-- EVAL_ARGS...]
#   -b  the riftlab binary (default build/bin/riftlab)     -s  seconds per run (default 60)
#   -S  seeds (default '1 2 3')                            -o  also keep eval stability's JSON in this file
#   -c  exit 1 when the acceptance (pooled <= 1.0 deg, every run <= 1.5 deg, no window over bound + 0.5) fails
#   -D  skip the demo comparison (it needs OSMesa)
#   EVAL_ARGS: passed to eval stability, and to the demo of the comparison (e.g. --set K=V, --config FILE)
set -euo pipefail
riftlab=build/bin/riftlab
seconds=60
seeds="1 2 3"
json_out=""
check=0
demo_check=1
usage="usage: $0 [-b RIFTLAB] [-s SECONDS] [-S 'SEEDS'] [-o JSON] [-c] [-D] [-- EVAL_ARGS...]"
while getopts "b:s:S:o:cDh" opt; do
    case "$opt" in
        b) riftlab="$OPTARG" ;;
        s) seconds="$OPTARG" ;;
        S) seeds="$OPTARG" ;;
        o) json_out="$OPTARG" ;;
        c) check=1 ;;
        D) demo_check=0 ;;
        h) echo "$usage"; exit 0 ;;
        *) echo "$usage" >&2; exit 2 ;;
    esac
done
shift $((OPTIND - 1))
eval_args=("$@")
if [ ! -x "$riftlab" ]; then
    echo "$0: $riftlab is not an executable (build it: cmake --build build --target riftlab, or give -b)" >&2
    exit 2
fi
command -v python3 >/dev/null || { echo "$0: python3 is needed for the summary" >&2; exit 2; }

tmp="$(mktemp -d "${TMPDIR:-/tmp}/riftlab-view-accuracy.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT

scenarios=$("$riftlab" sim --list | awk '{print $1}')
gap=0
sim_help="$("$riftlab" sim --help 2>&1 || true)"  # read whole: `| grep -q` under pipefail can fail on SIGPIPE
if grep -q -- '--gap' <<<"$sim_help"; then gap=1; fi

logs=()
: >"$tmp/headings.txt"
simulate() {  # NAME ARGS...: one log, its start heading noted
    local name="$1"
    shift
    local err
    if ! err=$("$riftlab" sim "$@" --seconds "$seconds" --out "$tmp/$name.csv" 2>&1); then
        printf '%s\n' "$err" >&2
        echo "$0: riftlab sim $* failed" >&2
        exit 1
    fi
    printf '%s %s\n' "$name" "$(printf '%s\n' "$err" | sed -n 's/.*start heading \([-0-9.e+]*\) deg.*/\1/p')" \
        >>"$tmp/headings.txt"
    logs+=("$tmp/$name.csv")
}
for sc in $scenarios; do
    for seed in $seeds; do simulate "${sc}_s${seed}" --scenario "$sc" --seed "$seed"; done
done
if [ "$gap" = 1 ]; then
    for seed in $seeds; do simulate "look_around_gap20-2_s${seed}" --scenario look_around --seed "$seed" --gap 20:2; done
else
    echo "note: riftlab sim has no --gap yet: the look_around --gap 20:2 runs are left out" >&2
fi

"$riftlab" eval stability "${logs[@]}" --json --quiet "${eval_args[@]}" >"$tmp/eval.json"
if [ -n "$json_out" ]; then cp "$tmp/eval.json" "$json_out"; fi

status=0
python3 - "$tmp/eval.json" "$tmp/headings.txt" "$check" <<'EOF' || status=$?
import json, sys
j = json.load(open(sys.argv[1]))
headings = dict(l.split(None, 1) for l in open(sys.argv[2]).read().splitlines() if l.strip())
check = sys.argv[3] == "1"

def f(v, fmt="%.3f"):
    return "never" if v is None else fmt % v

print("%-30s %8s %8s %8s %9s %9s %8s %9s %10s %9s" % ("run", "heading", "mean", "p99", "after_30s", "within_1",
                                                      "wm_max", "wm_bound", "over_+0.5", "windows"))
for r in j["files"]:
    print("%-30s %8s %8s %8s %9s %9s %8s %9s %10d %9d" % (
        r["name"], headings.get(r["name"], "?").strip(), f(r["display_mean_err_deg"]), f(r["display_p99_err_deg"]),
        f(r["display_mean_err_after_30s_deg"]), f(r["time_to_within_1deg_s"], "%.2f"), f(r["world_motion_max_deg_s"]),
        f(r["world_motion_bound_at_max_deg_s"]), r["world_motion_windows_over_bound_margin"],
        r["world_motion_windows"]))
p = j["pooled"]
worst = max(j["files"], key=lambda r: r["display_mean_err_after_30s_deg"] or 0.0)
print()
print("runs: %d (%d samples with truth)" % (len(j["files"]), p["truth_samples"]))
print("pooled display_mean_err_after_30s_deg: %s (acceptance <= 1.0)" % f(p["display_mean_err_after_30s_deg"]))
print("max per-run display_mean_err_after_30s_deg: %s (%s; acceptance <= 1.5)" % (
    f(p["max_file_mean_err_after_30s_deg"]), worst["name"]))
print("pooled display_mean_err_deg: %s, p99 %s; slowest time_to_within_1deg_s: %s" % (
    f(p["display_mean_err_deg"]), f(p["display_p99_err_deg"]), f(p["time_to_within_1deg_s"], "%.2f")))
print("world motion windows over the bound + 0.5 deg/s: %d of %d (acceptance 0); over the bound: %d; max %s deg/s" % (
    p["world_motion_windows_over_bound_margin"], p["world_motion_windows"], p["world_motion_windows_over_bound"],
    f(p["world_motion_max_deg_s"])))
ok = (p["display_mean_err_after_30s_deg"] is not None and p["display_mean_err_after_30s_deg"] <= 1.0 and
      p["max_file_mean_err_after_30s_deg"] is not None and p["max_file_mean_err_after_30s_deg"] <= 1.5 and
      p["world_motion_windows_over_bound_margin"] == 0)
print("acceptance: %s" % ("met" if ok else "NOT met"))
sys.exit(1 if check and not ok else 0)
EOF

if [ "$demo_check" = 1 ]; then
    # One look_around log (its first 10 s: 600 frames at 60 Hz), replayed by the demo with an empty config home,
    # against eval stability's display per sample.
    log="$tmp/look_around_s${seeds%% *}.csv"
    [ -f "$log" ] || log="${logs[0]}"
    name="$(basename "$log" .csv)"
    mkdir -p "$tmp/config"
    if env -u DISPLAY -u WAYLAND_DISPLAY XDG_CONFIG_HOME="$tmp/config" "$riftlab" demo --headless --replay "$log" \
        --frames 600 --png-every 0 --out "$tmp/demo" "${eval_args[@]}" >"$tmp/demo.txt" 2>&1; then
        "$riftlab" eval stability "$log" --out "$tmp/eval" --csv --quiet "${eval_args[@]}" >/dev/null
        printf 'demo check (%s): ' "$name"
        awk -F, -f "$(dirname "$0")/display-vs-demo.awk" \
            "$tmp/eval/stability_$name.csv" "$tmp/demo/frames.csv" || {
            echo "demo check: eval stability's display is NOT what the demo shows" >&2
            status=1
        }
    else
        echo "demo check skipped: riftlab demo --headless failed (OSMesa missing?):" >&2
        tail -3 "$tmp/demo.txt" >&2
    fi
fi
exit "$status"
