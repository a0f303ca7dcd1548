#!/usr/bin/env python3
"""Leave-one-recording-out cross-validation of the orientation filter's tuned defaults.

For each tuned parameter (the others at their defaults) every grid value is run once over all recordings with
`riftlab eval orientation --json --set fusion.KEY=VALUE`. For each held-out recording the value with the lowest mean
error over the other recordings is chosen, and the held-out recording is scored with it. The cross-validated figure
is the mean of those held-out scores; the in-sample figure is the mean at the default. A parameter whose folds all
choose the default, with a cross-validated figure equal to the in-sample one, was not tuned to the recordings.

Usage: scripts/cv-filter.py [--riftlab build/bin/riftlab] [--metric total_deg] [--mag on|off] [--params K,...]
                            [--start-before-movement S] FILE...
Prints a Markdown table (docs/orientation.md, "Cross-validated defaults").
"""
import argparse
import json
import statistics
import subprocess
import sys

# Tuned defaults of FusionParams (first) and the grids they are compared with.
GRIDS = {
    "fusion.mag_tau_s": (20, [10, 15, 20, 30, 45]),
    "fusion.mag_new_first_time_s": (2, [0.5, 1, 2, 5]),
    "fusion.bias_sigma_mag_rad_s": (0.008727, [0.001745, 0.004363, 0.008727, 0.01745]),
    "fusion.accel_lowpass_tau_s": (3, [1, 2, 3, 5, 8]),
    "fusion.mag_recover_time_s": (1.5, [0.5, 1, 1.5, 2, 3]),
    "fusion.mag_norm_threshold_rel": (0.1, [0.05, 0.1, 0.15, 0.2]),
    "fusion.rest_min_time_s": (1.5, [0.5, 1, 1.5, 3]),
    "fusion.mag_online_min_offset_rel": (0.1, [0.05, 0.1, 0.2, 0.5]),
    "fusion.mag_startup_slow_max_s": (7, [3, 5, 7, 10, 15, 20, 60, 3600]),
}


def run(riftlab, files, mag, sets, lead=None):
    cmd = [riftlab, "eval", "orientation", *files, "--json", "--quiet", "--mag", mag]
    if lead is not None:
        cmd += ["--start-before-movement", str(lead)]
    for s in sets:
        cmd += ["--set", s]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)["files"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--riftlab", default="build/bin/riftlab")
    ap.add_argument("--metric", default="total_deg")
    ap.add_argument("--mag", default="on", choices=["on", "off"])
    ap.add_argument("--params", default=",".join(GRIDS), help="comma-separated keys of GRIDS")
    ap.add_argument("--start-before-movement", type=float, default=None, metavar="S",
                    help="score the logs cut to start S s before their first movement (no initial rest)")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    if len(a.files) < 3:
        sys.exit("cv-filter: leave-one-out needs at least 3 recordings")
    defaults = run(a.riftlab, a.files, a.mag, [], a.start_before_movement)
    names = [f["name"] for f in defaults]
    cut = "" if a.start_before_movement is None else f", cut to start {a.start_before_movement} s before the movement"
    print(f"leave-one-recording-out over {len(names)} recordings, metric {a.metric}, mag {a.mag}{cut}\n")
    print("| parameter | default | grid | in-sample (default) | in-sample best (value) | cross-validated | "
          "folds choosing the default |")
    print("|---|---|---|---|---|---|---|")
    for key in a.params.split(","):
        default_v, grid = GRIDS[key]
        grid = [default_v] + [v for v in grid if v != default_v]  # ties go to the default (min keeps the first)
        err = {}  # value -> per-file metric
        for v in grid:
            err[v] = [f[a.metric] for f in run(a.riftlab, a.files, a.mag, [f"{key}={v}"], a.start_before_movement)]
        base = [f[a.metric] for f in defaults]
        held, chosen = [], []
        for i in range(len(names)):
            best = min(grid, key=lambda v: statistics.fmean(e for j, e in enumerate(err[v]) if j != i))
            chosen.append(best)
            held.append(err[best][i])
        best_all = min(grid, key=lambda v: statistics.fmean(err[v]))
        same = sum(1 for c in chosen if c == default_v)
        print(f"| `{key}` | {default_v} | {', '.join(map(str, sorted(grid)))} | {statistics.fmean(base):.3f} | "
              f"{statistics.fmean(err[best_all]):.3f} ({best_all}) | {statistics.fmean(held):.3f} | "
              f"{same} of {len(names)} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
