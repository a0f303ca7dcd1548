#!/usr/bin/env bash
# CI stage: every tracked C and C++ file is as the repo's .clang-format lays it out (clang-format --dry-run -Werror,
# Debian 12's clang-format 14). Fails naming each file that differs, with the command that fixes it.
# Usage: bash scripts/ci/format_check.sh
set -euo pipefail
source "$(dirname "$0")/common.sh"
stage_begin format

command -v clang-format >/dev/null || { echo "format: clang-format is not installed (scripts/setup.sh installs it)"; exit 1; }
echo "format: $(clang-format --version)"
mapfile -t files < <(git ls-files '*.c' '*.cc' '*.cpp' '*.h' '*.hpp')
[ ${#files[@]} -gt 0 ] || { echo "format: no tracked C/C++ files (not a git checkout?)"; exit 1; }
bad=()
for f in "${files[@]}"; do
    clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
    printf 'format: differs from .clang-format: %s\n' "${bad[@]}"
    echo "format: ${#bad[@]} of ${#files[@]} files differ; fix with: clang-format -i FILE (or git clang-format for a change)"
    exit 1
fi
echo "format: ${#files[@]} files, all as .clang-format lays them out"
