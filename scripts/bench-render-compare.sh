#!/usr/bin/env bash
# Side-by-side frame times of the renderer at several commits: this VM's (and many CI machines') speed changes by up
# to 2x from one minute to the next, so a comparison only holds between runs made alternately.
# Usage: scripts/bench-render-compare.sh [-n ROUNDS] [-f FRAMES] COMMIT[@ARGS]... ("." is the working tree's build/)
# Builds each commit's riftlab-bench (Release) in a worktree under ${TMPDIR:-/tmp}/riftlab-compare-<sha>, then runs
# `riftlab-bench render --frames FRAMES [ARGS]` for each in turn, ROUNDS times, and prints the medians per run.
# ARGS (after @, comma-separated) compare settings of one build: `. .@--full-resolution`.
set -euo pipefail
rounds=3
frames=60
while getopts "n:f:" opt; do
    case "$opt" in
        n) rounds="$OPTARG" ;;
        f) frames="$OPTARG" ;;
        *) echo "usage: $0 [-n ROUNDS] [-f FRAMES] COMMIT[@ARGS]..." >&2; exit 2 ;;
    esac
done
shift $((OPTIND - 1))
[ "$#" -ge 1 ] || { echo "usage: $0 [-n ROUNDS] [-f FRAMES] COMMIT[@ARGS]..." >&2; exit 2; }
root="$(cd "$(dirname "$0")/.." && pwd)"
benches=()
args=()
for item in "$@"; do
    c="${item%%@*}"
    extra=""
    [ "$item" != "$c" ] && extra="${item#*@}"
    args+=("${extra//,/ }")
    if [ "$c" = "." ]; then
        cmake --build "$root/build" --target riftlab-bench >/dev/null
        benches+=("$root/build/bin/riftlab-bench")
        continue
    fi
    sha="$(git -C "$root" rev-parse --short "$c")"
    dir="${TMPDIR:-/tmp}/riftlab-compare-$sha"
    [ -d "$dir" ] || git -C "$root" worktree add -f --detach "$dir" "$sha" >/dev/null
    cmake -S "$dir" -B "$dir/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$dir/build" --target riftlab-bench >/dev/null
    benches+=("$dir/build/bin/riftlab-bench")
done
for ((i = 0; i < rounds; ++i)); do
    for k in "${!benches[@]}"; do
        # shellcheck disable=SC2086  # ARGS split on purpose
        out="$("${benches[$k]}" render --frames "$frames" ${args[$k]} 2>&1)"
        figures="$(echo "$out" | grep -E '^render_(scene_left_ms|scene_right_ms|distortion_ms|frame_ms|frame_timewarp_ms|frame_cpu_ms)_median|^render_timewarp_extra' |
            sed 's/^render_//; s/_median//' | tr '\n' ' ')"
        echo "$(date -u +%H:%M:%S) $(eval echo "\${$((k + 1))}") $figures"
    done
done
