#!/usr/bin/env bash
# CI stage: ThreadSanitizer over the threaded code only: the device reader thread and its queue (tracker/hid,
# driven by the DK1 emulator through the emulated hidapi), the reliability tests that start threads, and the demo's
# desktop window drawing thread (app/platform/desktop_thread.hpp, on two OSMesa contexts). Build: the `tsan`
# preset (build-tsan, -O1 -g1, assertions on); only the test executables listed below are built, and each is run
# whole (its test cases are emulator-driven), so the stage stays a few minutes.
# Usage: bash scripts/ci/tsan.sh
set -euo pipefail
source "$(dirname "$0")/common.sh"
stage_begin tsan

export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$(cd "$(dirname "$0")" && pwd)/tsan.supp}"

# Test executable (CMake target) and the Catch2 test spec to run in it ("" = all of its test cases).
# Every one must exist (a renamed target would otherwise leave the stage passing with nothing run).
tsan_tests=(
    "riftlab_device_tests|"
    "riftlab_reliability_device_tests|"
    "riftlab_desktop_thread_tests|"
)

step cmake --preset tsan
targets=()
# The target list is read whole first: `ninja ... | grep -q` under pipefail fails when grep stops reading early
# (ninja gets SIGPIPE), which skipped every target and let the stage pass having run nothing.
all_targets="$(ninja -C build-tsan -t targets all 2>/dev/null)"
for entry in "${tsan_tests[@]}"; do
    t="${entry%%|*}"
    if grep -q "^${t}:" <<<"$all_targets"; then
        targets+=("$t")
    else
        echo "tsan: target ${t} does not exist (yet): skipped"
    fi
done
if [ ${#targets[@]} -ne ${#tsan_tests[@]} ]; then
    echo "tsan: ${#targets[@]} of the ${#tsan_tests[@]} threaded test targets exist: the stage fails rather than pass untested"
    exit 1
fi
step cmake --build build-tsan -j"$RIFTLAB_JOBS" --target "${targets[@]}"

failed=0
for entry in "${tsan_tests[@]}"; do
    t="${entry%%|*}"
    spec="${entry#*|}"
    exe="build-tsan/bin/${t}"
    [ -x "$exe" ] || continue
    echo "--- tsan: ${exe} ${spec}"
    t0=$(date +%s)
    if [ -n "$spec" ]; then "$exe" "$spec" || failed=1; else "$exe" || failed=1; fi
    echo "--- tsan: ${t} done in $(( $(date +%s) - t0 )) s"
done
exit "$failed"
