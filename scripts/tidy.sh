#!/usr/bin/env bash
# clang-tidy (clang-14) with the checks of .clang-tidy, which are errors, over the translation
# units of src/, render/src/ and bench/harness/ (the `softplan bench` harness). Needs a configured
# build folder with compile_commands.json (default build/, from `cmake --preset ci`).
# Every unit takes ~20 s of CPU (most of it parsing Eigen, OMPL and Bullet), about 35 minutes for
# the whole tree on two cores, so the CI run does not include it (docs/reliability.md, "CI time"):
# run it over what a change touched before it lands, `--since REV` (the units whose source or an
# included header of the same folder changed since REV), or over everything without it.
# Usage: scripts/tidy.sh [BUILD_DIR] [--since REV]
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
since=""
while [ $# -gt 0 ]; do
  case "$1" in
    --since) since=$2; shift 2 ;;
    *) build=$1; shift ;;
  esac
done
if [ ! -f "$build/compile_commands.json" ]; then
  echo "tidy: no $build/compile_commands.json; configure first (cmake --preset ci)" >&2
  exit 2
fi
pattern="$PWD/(src|render/src|bench/harness)/"
if [ -n "$since" ]; then
  # A changed .cpp, or the .cpp beside a changed .hpp (a header's own checks run through it).
  mapfile -t units < <(git diff --name-only --diff-filter=AMR "$since" -- src render/src bench/harness |
    sed -E 's/\.hpp$/.cpp/' | sort -u | while read -r f; do [ -f "$f" ] && echo "$f"; done)
  if [ "${#units[@]}" -eq 0 ]; then
    echo "tidy: nothing under src/, render/src/ or bench/harness/ changed since $since"
    exit 0
  fi
  pattern="$PWD/($(printf '%s|' "${units[@]}" | sed 's/|$//; s/\./\\./g'))\$"
  echo "tidy: ${#units[@]} units changed since $since"
fi
# The build's GCC-only warning flags are unknown to clang: not a finding.
run-clang-tidy-14 -p "$build" -j 2 -quiet -extra-arg=-Wno-unknown-warning-option \
  "$pattern" > "$build/clang-tidy.log" 2>&1 || {
  grep -E "(warning|error):" "$build/clang-tidy.log" | sort -u | head -50
  echo "tidy: clang-tidy found problems (full log: $build/clang-tidy.log)" >&2
  exit 1
}
echo "tidy: clean"
