#!/usr/bin/env python3
"""Cross-validation of the adaptive predictor's tuned defaults over the shared BROAD recordings (issue 17, point 6).

Calls the real binary: `riftlab eval prediction FILE --predictors none,adaptive --horizon-ms 20,40,60 --json
--no-files --set prediction.adaptive.KEY=VALUE ...` once per grid point and recording (the results are cached in the
--cache folder, default $TMPDIR/riftlab-cv-prediction, so a second run only prints).

Folds: the recordings of each group (slow 01/03/05, fast 07/09/21, translation 11/15) split by position, first
and third against second: half A = 01 05 07 21 11, half B = 03 09 15. Tune on one half, test on the other, both
ways. The score of a grid point on a set of recordings is the mean over recordings and horizons of
(mean / mean of no prediction + p99 / p99 of no prediction) / 2; a grid point whose worst error exceeds that of no
prediction on any training recording and horizon is not eligible. The test figures are pooled per group over the
test half by one more call with the chosen values, beside the figures of the shipped defaults on the same files,
and the issue's conditions (lowest mean and p99 of the four predictors, worst <= no prediction's, rest jitter <=
constant velocity's) are checked for both. Two selections are reported: over the whole grid, and with the window
bound on (secant_factor <= 3).

Usage: scripts/cv-prediction.py [--riftlab build/bin/riftlab] [--broad ../shared/data/broad] [--cache DIR]
"""
import argparse
import glob
import hashlib
import itertools
import json
import os
import subprocess
import sys
import tempfile

GRID = {
    "accel_window_s": [0.015, 0.020, 0.025],
    "jerk_gain": [0.2, 0.4, 0.6],
    "secant_factor": [2.0, 3.0, 100.0],  # 100: the window bound in effect off
}
DEFAULTS = {"accel_window_s": 0.020, "jerk_gain": 0.6, "secant_factor": 3.0}
GROUPS = {"slow": ["01", "03", "05"], "fast": ["07", "09", "21"], "translation": ["11", "15"]}
HALF_A = ["01", "05", "07", "21", "11"]
HALF_B = ["03", "09", "15"]
HORIZONS = "20,40,60"


def run_eval(riftlab, files, params, predictors, cache):
    args = [riftlab, "eval", "prediction", *files, "--predictors", predictors, "--horizon-ms", HORIZONS, "--json",
            "--no-files"]
    for k, v in sorted(params.items()):
        args += ["--set", f"prediction.adaptive.{k}={v}"]
    key = hashlib.sha1(" ".join([os.path.basename(f) for f in files] + args[len(files) + 3:]).encode()).hexdigest()
    path = os.path.join(cache, key + ".json")
    if os.path.exists(path):
        with open(path) as f:
            return json.load(f)
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    res = json.loads(out)["results"]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(res, f)
    os.replace(tmp, path)
    return res


def table(res):
    return {(r["predictor"], r["horizon_ms"]): r for r in res}


def score(per_file, ids):
    total, n, eligible = 0.0, 0, True
    for i in ids:
        t = per_file[i]
        for h in (20, 40, 60):
            a, z = t[("adaptive", h)], t[("none", h)]
            total += 0.5 * (a["mean_deg"] / z["mean_deg"] + a["p99_deg"] / z["p99_deg"])
            n += 1
            eligible = eligible and a["worst_deg"] <= z["worst_deg"]
    return total / n, eligible


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--riftlab", default="build/bin/riftlab")
    ap.add_argument("--broad", default="../shared/data/broad")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "riftlab-cv-prediction"))
    o = ap.parse_args()
    os.makedirs(o.cache, exist_ok=True)
    file_of = {}
    for ids in GROUPS.values():
        for i in ids:
            m = glob.glob(os.path.join(o.broad, i + "_*.csv.gz"))
            if len(m) != 1:
                sys.exit(f"cv-prediction: no single BROAD file {i}_*.csv.gz in {o.broad}")
            file_of[i] = m[0]
    points = [dict(zip(GRID, v)) for v in itertools.product(*GRID.values())]
    results = {}  # grid index -> file id -> table
    for p_i, p in enumerate(points):
        results[p_i] = {i: table(run_eval(o.riftlab, [f], p, "none,adaptive", o.cache)) for i, f in file_of.items()}
        print(f"\rgrid {p_i + 1}/{len(points)}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)

    def best(ids, allowed=lambda p: True):
        ranked = sorted((score(results[k], ids)[0], k) for k in results
                        if score(results[k], ids)[1] and allowed(points[k]))
        return ranked[0][1] if ranked else None

    def conditions(t, h):
        a = t[("adaptive", h)]
        others = [t[(p, h)] for p in ("none", "velocity", "acceleration")]
        return (all(a["mean_deg"] < x["mean_deg"] and a["p99_deg"] < x["p99_deg"] for x in others) and
                a["worst_deg"] <= t[("none", h)]["worst_deg"] and
                a["rest_jitter_deg"] <= t[("velocity", h)]["rest_jitter_deg"])

    def fmt(p):
        return " ".join(f"{k}={v:g}" for k, v in p.items())

    # Two selections: over the whole grid, and with the window bound on (secant_factor <= 3).
    for label, allowed in (("whole grid", lambda p: True), ("window bound on", lambda p: p["secant_factor"] <= 3)):
        k_all = best(list(file_of), allowed)
        print(f"== {label}: tuned on all 8 recordings: {fmt(points[k_all])}  (shipped defaults: {fmt(DEFAULTS)})")
        print("fold  group        h   CV mean   CV p99  CV worst | defaults mean   p99   worst | none worst  acc mean"
              "  acc p99  conditions CV / defaults")
        for train, test, name in ((HALF_A, HALF_B, "A->B"), (HALF_B, HALF_A, "B->A")):
            k = best(train, allowed)
            print(f"{name}: chosen on {' '.join(train)}: {fmt(points[k])}")
            for g, ids in GROUPS.items():
                files = [file_of[i] for i in ids if i in test]
                cv = table(run_eval(o.riftlab, files, points[k], "none,velocity,acceleration,adaptive", o.cache))
                ins = table(run_eval(o.riftlab, files, DEFAULTS, "none,velocity,acceleration,adaptive", o.cache))
                for h in (20, 40, 60):
                    a, d = cv[("adaptive", h)], ins[("adaptive", h)]
                    print(f"{name}  {g:<11} {h:3d} {a['mean_deg']:8.4f} {a['p99_deg']:8.4f} {a['worst_deg']:9.3f} |"
                          f" {d['mean_deg']:13.4f} {d['p99_deg']:7.4f} {d['worst_deg']:7.3f} |"
                          f" {cv[('none', h)]['worst_deg']:10.3f} {cv[('acceleration', h)]['mean_deg']:9.4f}"
                          f" {cv[('acceleration', h)]['p99_deg']:8.4f}  {'met' if conditions(cv, h) else 'NOT MET'}"
                          f" / {'met' if conditions(ins, h) else 'NOT MET'}")


if __name__ == "__main__":
    main()
