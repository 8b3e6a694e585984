#!/usr/bin/env bash
# Installs dependencies, builds softplan (Release, warnings as errors) and runs the whole test
# suite; then (only with SOFTPLAN_TIDY=1: it takes ~35 minutes on two cores, see
# docs/reliability.md, "CI time") runs clang-tidy with the checks of .clang-tidy as errors
# (scripts/tidy.sh); then fuzzes the scene loader and the OBJ reader for a bounded time (scripts/fuzz.sh,
# clang-14, SOFTPLAN_FUZZ_SECONDS per target, default 30, 0 skips); then the thread-determinism
# tests under ThreadSanitizer (SOFTPLAN_TSAN=0 skips); then runs the suite again under
# AddressSanitizer + UndefinedBehaviorSanitizer. The sanitizer presets build at -O1 -g1 (line
# tables for the reports' stack traces), which compiles in about 60% of -O2 -g's time.
# Usage: scripts/test.sh [--no-asan]
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache hits across clones: paths under the checkout are hashed relative to it.
export CCACHE_BASEDIR="$PWD"

# Each stage's wall time goes to stderr: the budget is ~45 minutes on a cold 2-core machine
# (docs/reliability.md, "CI time"), and a CI log then says where it went.
stage_start=$SECONDS
stage_done() {
  echo "test.sh: $1 took $((SECONDS - stage_start)) s" >&2
  stage_start=$SECONDS
}

bash scripts/install-deps.sh
stage_done "installing dependencies"

run_suite() {
  local preset=$1
  cmake --preset "$preset"
  cmake --build --preset "$preset"
  ctest --preset "$preset" -j2 --timeout 900
}

run_suite ci
stage_done "the Release build and suite"
if [ "${SOFTPLAN_TIDY:-0}" = "1" ]; then
  bash scripts/tidy.sh build
  stage_done "clang-tidy"
fi
fuzz_seconds=${SOFTPLAN_FUZZ_SECONDS:-30}
if [ "$fuzz_seconds" != "0" ]; then
  bash scripts/fuzz.sh "$fuzz_seconds"
  stage_done "fuzzing"
fi
# ThreadSanitizer over the thread-determinism tests only (tests/plan/thread_determinism_test.cpp:
# runs in threads equal runs in sequence); OMPL and Boost are not instrumented (tests/tsan.supp).
# A few minutes cold on two cores. SOFTPLAN_TSAN=0 skips.
if [ "${SOFTPLAN_TSAN:-1}" != "0" ]; then
  cmake --preset tsan
  cmake --build --preset tsan
  TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:suppressions=$PWD/tests/tsan.supp} \
    build-tsan/bin/thread_determinism_tests
  stage_done "ThreadSanitizer"
fi
if [ "${1:-}" != "--no-asan" ]; then
  # halt_on_error keeps a first report from being buried; detect_leaks stays on.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp}
  run_suite ci-asan
  stage_done "the ASan+UBSan build and suite"
fi
