#!/usr/bin/env python3
"""CI stage: the include graph of every tracked C/C++ file points only down.

Reads each tracked file's `#include "..."` (resolved next to the including file, then from the repository root;
includes of files that are not tracked, such as generated or system headers, are not edges), maps every file to
its folder (a unit; tracker/tracker.{hpp,cpp}, the Tracker facade, is a unit of its own above the folders it
composes) and every unit to its build target, and fails on
  - an include loop between files, between folders or between targets;
  - an arrow from a lower layer to a higher one, or between two folders of the same layer (LAYERS below);
  - a tracked C/C++ file in a folder that no layer names;
  - more than MAX_APP_ROOT_FILES .cpp/.hpp files directly in app/ (the rest of app/ lives in its folders).
Usage: python3 scripts/ci/include_graph.py [--graph]   (--graph: print the folder graph too)
Python 3 standard library only; run from anywhere inside the checkout.
"""
import fnmatch
import os
import re
import subprocess
import sys

# Layers, lowest first. A unit may include its own files and units of lower layers only; units of one layer are
# peers and do not include each other. Patterns are fnmatch patterns on unit names.
LAYERS = [
    ["base"],  # Expected<T> / Error
    ["tracker"],  # the core's vocabulary: math, units, frames, imu_sample
    ["tracker/body", "tracker/calibration", "tracker/dk1", "tracker/predict", "tracker/sim"],
    ["tracker/fusion", "tracker/emulator"],  # fusion uses calibration; the emulator speaks the dk1 protocol
    ["tracker/tracker"],  # the Tracker facade: fusion + prediction + body models
    ["tracker/eval"],
    ["tracker/log", "tracker/hid"],  # the core's edges: files (zlib) and hidapi (threads); the core never includes them
    ["render"],
    ["app/common"],
    ["app/config"],
    ["app/sources"],
    ["app/plot"],
    ["app/eval"],
    ["app/ui", "app/platform"],  # the UI knows nothing of windows or GL; the platform nothing of the UI
    ["app/demo"],
    ["app/commands"],
    ["app/cli"],
    ["app"],  # main.cpp
    ["bench"],
    ["tests/support"],
    ["tests/*"],  # every test folder; they may share helpers (no loops, checked below)
]
# Layers whose units may include each other (still without loops).
OPEN_LAYERS = {"tests/*"}

# Build targets by unit (first matching pattern); a unit not listed is its own target.
TARGETS = [
    ("base", "riftlab_base"),
    ("tracker/log", "riftlab_log"),
    ("tracker/hid", "riftlab_hid"),
    ("tracker", "riftlab_tracker"),
    ("tracker/*", "riftlab_tracker"),
    ("render", "riftlab_render"),
    ("app/*", "riftlab_{folder}"),
    ("app", "riftlab"),
    ("bench", "riftlab-bench"),
    ("tests/*", "tests:{folder}"),
]

MAX_APP_ROOT_FILES = 4
EXTENSIONS = (".c", ".cc", ".cpp", ".h", ".hpp")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def unit_of(path):
    if path in ("tracker/tracker.hpp", "tracker/tracker.cpp"):
        return "tracker/tracker"
    return os.path.dirname(path)


def layer_of(unit):
    for rank, patterns in enumerate(LAYERS):
        for p in patterns:
            if fnmatch.fnmatchcase(unit, p):
                return rank, p
    return None, None


def target_of(unit):
    for pattern, name in TARGETS:
        if fnmatch.fnmatchcase(unit, pattern):
            return name.format(folder=unit.replace("/", "_"))
    return unit


def strongly_connected(nodes, edges):
    """Tarjan's algorithm (iterative); returns the components of more than one node, or with a self-edge."""
    index, low, on_stack, stack, comps = {}, {}, set(), [], []
    counter = [0]
    for root in sorted(nodes):
        if root in index:
            continue
        work = [(root, iter(sorted(edges.get(root, ()))))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(edges.get(w, ())))))
                    advanced = True
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1 or v in edges.get(v, ()):
                    comps.append(sorted(comp))
    return comps


def cycle_in(comp, edges):
    """One cycle through the component's first node, as a list a -> b -> ... -> a (breadth-first, shortest)."""
    members = set(comp)
    start = comp[0]
    prev = {start: None}
    queue = [start]
    while queue:
        v = queue.pop(0)
        for w in sorted(edges.get(v, ())):
            if w == start:
                path = [v]
                while prev[path[-1]] is not None:
                    path.append(prev[path[-1]])
                return list(reversed(path)) + [start]
            if w in members and w not in prev:
                prev[w] = v
                queue.append(w)
    return comp + [comp[0]]


def main():
    show_graph = "--graph" in sys.argv[1:]
    root = subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True, text=True, check=True)
    root = root.stdout.strip()
    listed = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True, text=True, check=True)
    files = sorted(f for f in listed.stdout.split("\0") if f.endswith(EXTENSIONS))
    tracked = set(files)
    errors = []

    file_edges = {f: set() for f in files}
    where = {}  # (from, to) -> "file:line" of the first include making the edge
    for f in files:
        try:
            with open(os.path.join(root, f), encoding="utf-8", errors="replace") as text:
                lines = text.readlines()
        except OSError as e:
            errors.append(f"{f}: cannot read ({e.strerror})")
            continue
        for n, line in enumerate(lines, 1):
            m = INCLUDE_RE.match(line)
            if not m:
                continue
            name = m.group(1)
            beside = os.path.normpath(os.path.join(os.path.dirname(f), name))
            target = beside if beside in tracked else (os.path.normpath(name) if os.path.normpath(name) in tracked else None)
            if target is None or target == f:
                continue
            file_edges[f].add(target)
            where.setdefault((f, target), f"{f}:{n}")

    units = {f: unit_of(f) for f in files}
    for f in files:
        if layer_of(units[f])[0] is None:
            errors.append(f"{f}: its folder '{units[f]}' is in no layer of scripts/ci/include_graph.py (LAYERS)")

    unit_edges, unit_where = {}, {}
    for f, tos in file_edges.items():
        for t in tos:
            a, b = units[f], units[t]
            if a == b:
                continue
            unit_edges.setdefault(a, set()).add(b)
            unit_where.setdefault((a, b), where[(f, t)] + f' includes "{t}"')

    # Layer arrows.
    for (a, b), at in sorted(unit_where.items()):
        ra, pa = layer_of(a)
        rb, pb = layer_of(b)
        if ra is None or rb is None:
            continue
        if rb > ra:
            errors.append(f"upward include: {a} (layer {ra}) -> {b} (layer {rb}, higher): {at}")
        elif rb == ra and pa not in OPEN_LAYERS:
            errors.append(f"include between peers of layer {ra}: {a} -> {b}: {at}")

    # Loops: files, folders, targets.
    for comp in strongly_connected(set(files), file_edges):
        errors.append("include loop between files: " + " -> ".join(cycle_in(comp, file_edges)))
    for comp in strongly_connected(set(units.values()), unit_edges):
        cyc = cycle_in(comp, unit_edges)
        steps = "; ".join(unit_where[(cyc[i], cyc[i + 1])] for i in range(len(cyc) - 1))
        errors.append("include loop between folders: " + " -> ".join(cyc) + f" ({steps})")
    target_edges = {}
    for (a, b) in unit_where:
        ta, tb = target_of(a), target_of(b)
        if ta != tb:
            target_edges.setdefault(ta, set()).add(tb)
    for comp in strongly_connected(set(target_edges) | {t for s in target_edges.values() for t in s}, target_edges):
        errors.append("include loop between targets: " + " -> ".join(cycle_in(comp, target_edges)))

    # app/'s root.
    app_root = [f for f in files if f.startswith("app/") and "/" not in f[4:] and f.endswith((".cpp", ".hpp"))]
    if len(app_root) > MAX_APP_ROOT_FILES:
        errors.append(f"app/ holds {len(app_root)} .cpp/.hpp files directly (at most {MAX_APP_ROOT_FILES}): "
                      + " ".join(app_root))

    if show_graph:
        for a in sorted(unit_edges):
            print(f"{a} -> {' '.join(sorted(unit_edges[a]))}")
    n_edges = sum(len(v) for v in file_edges.values())
    if errors:
        for e in errors:
            print(f"include-graph: {e}")
        print(f"include-graph: FAILED: {len(errors)} problem(s) in {len(files)} files, {n_edges} includes "
              "(layers: scripts/ci/include_graph.py)")
        return 1
    print(f"include-graph: {len(files)} files, {n_edges} includes, {len(set(units.values()))} folders in "
          f"{len(LAYERS)} layers: no loops, every arrow points down; app/ root: {len(app_root)} files "
          f"(at most {MAX_APP_ROOT_FILES})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
