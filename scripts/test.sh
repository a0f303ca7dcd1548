#!/usr/bin/env bash
# Installs what is needed, builds riftlab (Release) and runs the whole test suite (every label but `slow`).
# Usage: bash scripts/test.sh            (from anywhere; CI runs exactly this through .ci/run)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" -LE slow
