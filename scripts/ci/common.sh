#!/usr/bin/env bash
# Shared helpers of the CI stage scripts (sourced, not run): repository root, job count, stage timing.
# Every stage prints "stage <name>: <status> in <seconds> s" as its last line, so test.sh logs show wall times.

RIFTLAB_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
RIFTLAB_JOBS="${RIFTLAB_JOBS:-$(nproc)}"
cd "$RIFTLAB_ROOT"

stage_begin() {
    STAGE_NAME="$1"
    STAGE_T0=$(date +%s)
    echo "=== stage ${STAGE_NAME}: start $(date -u +%H:%M:%SZ) (jobs ${RIFTLAB_JOBS})"
    trap 'stage_end_trap $?' EXIT
}

stage_end_trap() {
    local rc=$1
    local t1
    t1=$(date +%s)
    if [ "$rc" -eq 0 ]; then
        echo "=== stage ${STAGE_NAME}: passed in $((t1 - STAGE_T0)) s"
    else
        echo "=== stage ${STAGE_NAME}: FAILED (exit ${rc}) after $((t1 - STAGE_T0)) s"
    fi
}

# Prints and runs a command, with the time it took.
step() {
    local t0 t1
    t0=$(date +%s)
    echo "--- $*"
    "$@"
    t1=$(date +%s)
    echo "--- done in $((t1 - t0)) s: $1 ${2:-}"
}
