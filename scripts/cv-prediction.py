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

With --schedule (issue 29, point 2): the horizon schedule of (4) (prediction.adaptive.still_speed_rad_s and
jitter_speed_rad_s) over BROAD's 8 recordings and the 10 head-motion traces together (each run once through
`riftlab sim --trajectory TRACE --seed 1`, cached). Grid: still speed 0 / 0.01 / 0.02 / 0.03 rad/s (kept below the
0.05 rad/s still speed of the rest-jitter figure, so that figure still measures the schedule) x full speed 0.1 / 0.125
/ 0.15 / 0.2 / 0.25 / 0.3 / 0.35 rad/s, still < full; the other parameters at their defaults. Score on a training set:
the mean over its data sets of the mean over recordings and horizons of (mean / mean of no prediction + p99 / p99 of
no prediction) / 2; eligible only if on every training recording and horizon the worst error is no larger than no
prediction's and the rest jitter no larger than constant velocity's. Folds: leave one data set out (BROAD -> head
motion, head motion -> BROAD: the held-out data set pooled per group with the chosen values, all four predictors,
the issue's conditions checked, beside the previous schedule 0 / 0.35), and leave one recording out (18 folds: the
choice made without each recording).

Usage: scripts/cv-prediction.py [--riftlab build/bin/riftlab] [--broad ../shared/data/broad] [--cache DIR]
       scripts/cv-prediction.py --schedule [--headmotion ../shared/data/headmotion] [--jobs 2] [...]
"""
import argparse
import concurrent.futures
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


SCHEDULE_STILL = [0.0, 0.01, 0.02, 0.03]
SCHEDULE_FULL = [0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.35]
SCHEDULE_BEFORE = {"still_speed_rad_s": 0.0, "jitter_speed_rad_s": 0.35}  # before issue 29
SCHEDULE_GROUPS = {"slow": ["01", "03", "05"], "fast": ["07", "09", "21"], "translation": ["11", "15"]}


def conditions(t, h):
    """The issue's conditions at horizon h: (4) has the lowest mean and p99 of the four predictors, a worst error no
    larger than no prediction's and a rest jitter no larger than constant velocity's."""
    a = t[("adaptive", h)]
    others = [t[(p, h)] for p in ("none", "velocity", "acceleration")]
    return (all(a["mean_deg"] < x["mean_deg"] and a["p99_deg"] < x["p99_deg"] for x in others) and
            a["worst_deg"] <= t[("none", h)]["worst_deg"] and
            a["rest_jitter_deg"] <= t[("velocity", h)]["rest_jitter_deg"])


def fmt(p):
    return " ".join(f"{k}={v:g}" for k, v in p.items())


def held_out(o, files, chosen, other):
    """Tables of all four predictors over files pooled, with the chosen values and with the other (defaults)."""
    allp = "none,velocity,acceleration,adaptive"
    return (table(run_eval(o.riftlab, files, chosen, allp, o.cache)),
            table(run_eval(o.riftlab, files, other, allp, o.cache)))


def fold_row(name, g, h, cv, other, jitter=False):
    """One row of a fold's held-out table: (4) with the chosen values, with the other values, the references."""
    a, d = cv[("adaptive", h)], other[("adaptive", h)]
    j = (lambda x: f" {x['rest_jitter_deg']:10.3g}") if jitter else (lambda x: "")
    row = (f"{name}  {g:<11} {h:3d} {a['mean_deg']:8.4f} {a['p99_deg']:8.4f} {a['worst_deg']:9.3f}{j(a)} |"
           f" {d['mean_deg']:13.4f} {d['p99_deg']:7.4f} {d['worst_deg']:7.3f}{j(d)} |"
           f" {cv[('none', h)]['worst_deg']:10.3f} {cv[('acceleration', h)]['mean_deg']:9.4f}"
           f" {cv[('acceleration', h)]['p99_deg']:8.4f}")
    if jitter:
        row += f" {cv[('velocity', h)]['rest_jitter_deg']:11.3g}"
    print(f"{row}  {'met' if conditions(cv, h) else 'NOT MET'} / {'met' if conditions(other, h) else 'NOT MET'}")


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


def schedule_cv(o):
    """The horizon schedule's cross-validation over BROAD and the head-motion traces (see the module's text)."""
    file_of, group_of = {}, {}
    for g, ids in SCHEDULE_GROUPS.items():
        for i in ids:
            m = glob.glob(os.path.join(o.broad, i + "_*.csv.gz"))
            if len(m) != 1:
                sys.exit(f"cv-prediction: no single BROAD file {i}_*.csv.gz in {o.broad}")
            file_of[i], group_of[i] = m[0], g
    traces = sorted(glob.glob(os.path.join(o.headmotion, "nasrabadi2019_*.csv")))
    if len(traces) != 10:
        sys.exit(f"cv-prediction: expected the 10 head-motion traces in {o.headmotion}, found {len(traces)}")
    sim_dir = os.path.join(o.cache, "headmotion")
    os.makedirs(sim_dir, exist_ok=True)
    for t in traces:
        name = os.path.basename(t)[len("nasrabadi2019_"):-len(".csv")]
        log = os.path.join(sim_dir, os.path.basename(t))
        if not os.path.exists(log):
            subprocess.run([o.riftlab, "sim", "--trajectory", t, "--seed", "1", "--out", log], check=True,
                           capture_output=True)
        file_of[name], group_of[name] = log, "headmotion"
    dataset = {i: ("headmotion" if g == "headmotion" else "broad") for i, g in group_of.items()}
    ids = list(file_of)
    points = [{"still_speed_rad_s": a, "jitter_speed_rad_s": b} for a in SCHEDULE_STILL for b in SCHEDULE_FULL if a < b]
    base = {}  # file id -> table of none, velocity, acceleration (independent of the grid)
    res = {}   # (point index, file id) -> table of adaptive
    with concurrent.futures.ThreadPoolExecutor(max_workers=o.jobs) as ex:
        futs = {ex.submit(run_eval, o.riftlab, [file_of[i]], {}, "none,velocity,acceleration", o.cache): ("b", i)
                for i in ids}
        for k, p in enumerate(points):
            for i in ids:
                futs[ex.submit(run_eval, o.riftlab, [file_of[i]], p, "adaptive", o.cache)] = (k, i)
        for n, f in enumerate(concurrent.futures.as_completed(futs)):
            k, i = futs[f]
            (base.__setitem__(i, table(f.result())) if k == "b" else res.__setitem__((k, i), table(f.result())))
            print(f"\rruns {n + 1}/{len(futs)}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)

    def score(k, train):
        per = {}
        for i in train:
            for h in (20, 40, 60):
                a, z = res[(k, i)][("adaptive", h)], base[i][("none", h)]
                per.setdefault(dataset[i], []).append(0.5 * (a["mean_deg"] / z["mean_deg"] + a["p99_deg"] / z["p99_deg"]))
        return sum(sum(v) / len(v) for v in per.values()) / len(per)

    def eligible(k, train):
        return all(res[(k, i)][("adaptive", h)]["worst_deg"] <= base[i][("none", h)]["worst_deg"] and
                   res[(k, i)][("adaptive", h)]["rest_jitter_deg"] <= base[i][("velocity", h)]["rest_jitter_deg"]
                   for i in train for h in (20, 40, 60))

    def best(train):
        ranked = sorted((score(k, train), k) for k in range(len(points)) if eligible(k, train))
        return ranked[0][1] if ranked else None



    k_all = best(ids)
    print(f"== schedule: tuned on all {len(ids)} recordings: {fmt(points[k_all])}  (before: {fmt(SCHEDULE_BEFORE)})")
    print("fold           group        h   CV mean   CV p99  CV worst  CV jitter | before mean     p99   worst"
          "     jitter | none worst  acc mean  acc p99  vel jitter  conditions CV / before")
    for name, held in (("BROAD -> head", "headmotion"), ("head -> BROAD", "broad")):
        train = [i for i in ids if dataset[i] != held]
        k = best(train)
        print(f"{name}: chosen on {len(train)} recordings: {fmt(points[k])}")
        groups = sorted({group_of[i] for i in ids if dataset[i] == held})
        for g in groups:
            files = [file_of[i] for i in ids if group_of[i] == g]
            cv, bf = held_out(o, files, points[k], SCHEDULE_BEFORE)
            for h in (20, 40, 60):
                fold_row(name, g, h, cv, bf, jitter=True)
    print("leave one recording out: the choice without it; the held-out recording's adaptive mean / p99 (20, 40, 60"
          " ms) and whether its worst <= none's and its jitter <= velocity's")
    chosen = {}
    for i in ids:
        k = best([x for x in ids if x != i])
        chosen[i] = k
        t = res[(k, i)]
        ok = all(t[("adaptive", h)]["worst_deg"] <= base[i][("none", h)]["worst_deg"] and
                 t[("adaptive", h)]["rest_jitter_deg"] <= base[i][("velocity", h)]["rest_jitter_deg"] for h in (20, 40, 60))
        figs = "  ".join(f"{t[('adaptive', h)]['mean_deg']:.4f} / {t[('adaptive', h)]['p99_deg']:.4f}" for h in (20, 40, 60))
        print(f"  {i:<8} {fmt(points[k])}: {figs}  {'met' if ok else 'NOT MET'}")
    if len(set(chosen.values())) == 1:
        print(f"every fold chose {fmt(points[k_all]) if chosen[ids[0]] == k_all else fmt(points[chosen[ids[0]]])}: "
              "the pooled out-of-sample figures are those of that point")
    else:
        print("the folds chose different points:", sorted({fmt(points[k]) for k in chosen.values()}))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--riftlab", default="build/bin/riftlab")
    ap.add_argument("--broad", default="../shared/data/broad")
    ap.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "riftlab-cv-prediction"))
    ap.add_argument("--schedule", action="store_true", help="the horizon schedule over BROAD and the head motion")
    ap.add_argument("--headmotion", default="../shared/data/headmotion")
    ap.add_argument("--jobs", type=int, default=2, help="runs at once (--schedule)")
    o = ap.parse_args()
    os.makedirs(o.cache, exist_ok=True)
    if o.schedule:
        schedule_cv(o)
        return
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
                cv, ins = held_out(o, files, points[k], DEFAULTS)
                for h in (20, 40, 60):
                    fold_row(name, g, h, cv, ins)


if __name__ == "__main__":
    main()
