#!/usr/bin/env bash
# Installs what is needed, builds riftlab (Release) and runs the demo: a connected DK1 if there is one, otherwise
# the built-in simulated head; a window if there is a display, otherwise headless frames written to disk.
# Extra arguments go to `riftlab demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
exec build/bin/riftlab demo "$@"
