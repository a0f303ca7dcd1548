#!/usr/bin/env bash
# Installs what is needed, builds riftlab and runs the whole test suite, as CI does (.ci/run runs exactly this):
#   1. Release build, every ctest test (labels unit, gl = OSMesa golden images, broad = BROAD accuracy when
#      ../shared/data/broad exists, headmotion when ../shared/data/headmotion does);
#   2. ASan + UBSan build, the `unit` label (scripts/ci/asan.sh);
#   3. TSan build, the threaded tests: device reader thread and queue on the emulated hidapi (scripts/ci/tsan.sh);
#   4. libFuzzer: a short run of every fuzz target but fuzz_cli (scripts/ci/fuzz.sh --light; RIFTLAB_FUZZ_SECONDS, default 45).
#   5. package: the Debian package from the Release build, unpacked elsewhere and run from an unrelated folder; its
#      frame must match the golden image (scripts/ci/package_check.sh).
#   6. format: every tracked C/C++ file as .clang-format lays it out (scripts/ci/format_check.sh).
#   7. include graph: every tracked C/C++ file's #include "..." read, files mapped to folders and targets; fails on an
#      include loop (files, folders, targets), on an arrow from a lower layer to a higher one (the layer order is
#      written in the script: base < tracker/* < render < app/common < ... < app/cli < bench < tests), and on more
#      than 4 .cpp/.hpp files directly in app/ (scripts/ci/include_graph.py).
# Every stage runs even when an earlier one failed; the exit code is non-zero if any failed.
# Usage: bash scripts/test.sh [--quick]     (--quick: stage 1 only)
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh || exit 1

quick=0
[ "${1:-}" = "--quick" ] && quick=1
jobs="$(nproc)"
results=()
failed=0
t_start=$(date +%s)

run_stage() {
    local name="$1"; shift
    local t0 rc
    t0=$(date +%s)
    echo "=============== ${name}"
    "$@"
    rc=$?
    results+=("${name}: $([ $rc -eq 0 ] && echo passed || echo "FAILED (exit $rc)") in $(( $(date +%s) - t0 )) s")
    [ $rc -eq 0 ] || failed=$((failed + 1))
}

release_stage() {
    cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release &&
        cmake --build build -j"$jobs" &&
        ctest --test-dir build --output-on-failure -j"$jobs" 2>&1 | tee build/ctest-release.log
}

run_stage "release build + tests" release_stage
if [ $quick -eq 0 ]; then
    run_stage "asan+ubsan" bash scripts/ci/asan.sh
    run_stage "tsan" bash scripts/ci/tsan.sh
    run_stage "fuzz" bash scripts/ci/fuzz.sh --light --seconds "${RIFTLAB_FUZZ_SECONDS:-45}"
    run_stage "package" bash scripts/ci/package_check.sh build
    run_stage "format" bash scripts/ci/format_check.sh
    run_stage "include graph" python3 scripts/ci/include_graph.py
fi

echo "=============== summary ($(( $(date +%s) - t_start )) s in all)"
printf '%s\n' "${results[@]}"
# The Release run's failed tests by name, then its ctest line, close the log (CI reads the tail); stages that failed
# make the exit code non-zero.
sed -n '/The following tests FAILED:/,$p' build/ctest-release.log 2>/dev/null | grep -E "^\s+[0-9]+ - " || true
grep -E "tests passed, [0-9]+ tests failed out of" build/ctest-release.log 2>/dev/null | tail -1
[ $failed -eq 0 ]
