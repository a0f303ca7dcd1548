#!/usr/bin/env python3
"""Downloads BROAD trials and writes them as the gzip CSV riftlab reads (the format of ../shared/data/broad).

BROAD: D. Laidig, M. Caruso, A. Cereatti, T. Seel, "BROAD - A Benchmark for Robust Inertial Orientation
Estimation", Data 6(7):72, 2021, https://doi.org/10.3390/data6070072; GitHub dlaidig/broad; licensed CC BY 4.0
(https://creativecommons.org/licenses/by/4.0/): keep this attribution with the converted files.

    python3 scripts/broad-to-csv.py OUTDIR [--trials 01,03,...] [--commit SHA]

Needs network access (github.com) and python3-h5py (HDF5 files) or python3-scipy (the .mat files, used where a
trial has no HDF5 file): `sudo apt install python3-h5py python3-scipy`. Writes OUTDIR/<trial>.csv.gz with

    t_s, gyr_x..z (rad/s), acc_x..z (m/s^2), mag_x..z (uT), gt_qw..gt_qz (optical, scalar first; nan when lost),
    movement (0/1)

t_s = i / fs with fs = 2000/7 Hz (Ts = 3.5 ms, written %.6f), the other numbers with 9 significant digits (%.9g), nothing resampled or
filtered: the conversion described in ../shared/data/broad/README.md. Then
`cmake -DRIFTLAB_BROAD_DIR=OUTDIR ...` for the tests, or `riftlab eval orientation OUTDIR/*.csv.gz`.
Not run by the tests (they may not use the network).
"""
import argparse
import gzip
import io
import math
import os
import sys
import urllib.error
import urllib.request

COMMIT = "7e2f8189bb4a3ac91eae32c69b6bc87f08a6e2ad"  # the commit the shared copy was converted from
FS_HZ = 2000.0 / 7.0
# The odd-numbered trials (the even ones are a held-out set in the shared copy).
TRIALS = [
    "01_undisturbed_slow_rotation_A", "03_undisturbed_slow_rotation_C", "05_undisturbed_slow_rotation_with_breaks_B",
    "07_undisturbed_fast_rotation_B", "09_undisturbed_fast_rotation_with_breaks_B", "11_undisturbed_slow_translation_B",
    "15_undisturbed_fast_translation_A", "21_undisturbed_fast_combined", "25_disturbed_tapping_B",
    "27_disturbed_phone_vibration_B", "29_disturbed_stationary_magnet_B", "31_disturbed_stationary_magnet_D",
    "33_disturbed_attached_magnet_2cm", "35_disturbed_attached_magnet_4cm",
]
FIELDS = ("imu_gyr", "imu_acc", "imu_mag", "opt_quat", "movement")


def fetch(url):
    with urllib.request.urlopen(url, timeout=120) as r:
        return r.read()


def load_trial(name, commit):
    """The trial's arrays (FIELDS), from data_hdf5/ or, where that is missing, data_mat/."""
    base = f"https://github.com/dlaidig/broad/raw/{commit}"
    try:
        data = fetch(f"{base}/data_hdf5/{name}.hdf5")
        import h5py  # python3-h5py
        with h5py.File(io.BytesIO(data), "r") as f:
            return {k: f[k][()] for k in FIELDS}
    except urllib.error.HTTPError as e:
        if e.code != 404:
            raise
    data = fetch(f"{base}/data_mat/{name}.mat")
    import scipy.io  # python3-scipy
    m = scipy.io.loadmat(io.BytesIO(data), squeeze_me=True)
    return {k: m[k] for k in FIELDS}


def fmt(x):
    x = float(x)
    return "nan" if math.isnan(x) else f"{x:.9g}"


def write_csv(arrays, path):
    """Writes the arrays as riftlab's BROAD CSV (gzip), through a temporary file renamed over `path`."""
    n = len(arrays["movement"])
    for k in FIELDS:
        if len(arrays[k]) != n:
            sys.exit(f"broad-to-csv: {path}: {k} has {len(arrays[k])} rows, movement {n}")
    tmp = path + ".partial"
    with gzip.open(tmp, "wt", newline="\n") as out:
        out.write("t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,gt_qw,gt_qx,gt_qy,gt_qz,movement\n")
        for i in range(n):
            row = [f"{i / FS_HZ:.6f}"]
            for k in ("imu_gyr", "imu_acc", "imu_mag", "opt_quat"):
                row += [fmt(v) for v in arrays[k][i]]
            row.append("1" if arrays["movement"][i] else "0")
            out.write(",".join(row) + "\n")
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("outdir")
    ap.add_argument("--trials", help="comma-separated trial numbers (default: the 14 odd-numbered ones)")
    ap.add_argument("--commit", default=COMMIT)
    a = ap.parse_args()
    trials = TRIALS
    if a.trials:
        wanted = set(a.trials.split(","))
        trials = [t for t in TRIALS if t[:2] in wanted]
        if len(trials) != len(wanted):
            sys.exit(f"broad-to-csv: unknown trial number in {a.trials} (known: {' '.join(t[:2] for t in TRIALS)})")
    os.makedirs(a.outdir, exist_ok=True)
    for t in trials:
        path = os.path.join(a.outdir, t + ".csv.gz")
        print(f"broad-to-csv: {t} ...", file=sys.stderr)
        write_csv(load_trial(t, a.commit), path)
    print(f"broad-to-csv: wrote {len(trials)} trial(s) to {a.outdir} (BROAD, CC BY 4.0: keep the attribution)",
          file=sys.stderr)


if __name__ == "__main__":
    main()
