#!/usr/bin/env bash
# clang-tidy (clang-14) over every translation unit of src/, render/src/ and bench/harness/ (the
# `softplan bench` harness) with the checks of .clang-tidy, which are errors. Needs a configured
# build folder with compile_commands.json (default build/, from `cmake --preset ci`).
# Usage: scripts/tidy.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
if [ ! -f "$build/compile_commands.json" ]; then
  echo "tidy: no $build/compile_commands.json; configure first (cmake --preset ci)" >&2
  exit 2
fi
# The build's GCC-only warning flags are unknown to clang: not a finding.
run-clang-tidy-14 -p "$build" -j 2 -quiet -extra-arg=-Wno-unknown-warning-option \
  "$PWD/(src|render/src|bench/harness)/" > "$build/clang-tidy.log" 2>&1 || {
  grep -E "(warning|error):" "$build/clang-tidy.log" | sort -u | head -50
  echo "tidy: clang-tidy found problems (full log: $build/clang-tidy.log)" >&2
  exit 1
}
echo "tidy: clean"
