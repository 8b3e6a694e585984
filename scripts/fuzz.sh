#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 (ASan + UBSan) and runs each for a bounded time on a
# seed corpus made from the shipped scenes and meshes. Usage: scripts/fuzz.sh [seconds-per-target]
# A crash leaves its input in build-fuzz/crashes/: add it to tests/scene/bad/ as a corpus case.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}

cmake -S . -B build-fuzz -G Ninja -DSOFTPLAN_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DSOFTPLAN_WERROR=ON
cmake --build build-fuzz -j2 --target fuzz_scene_loader fuzz_obj fuzz_tet

corpus=build-fuzz/corpus
mkdir -p "$corpus/scene" "$corpus/obj" "$corpus/tet" build-fuzz/crashes
cp scenes/*.yaml "$corpus/scene/"
cp tests/scene/bad/*.yaml "$corpus/scene/" 2>/dev/null || true
# The mesh fuzzer reads a format byte first (0 obj, 1 stl, 2 off, 3 ply, as in fuzz_obj.cpp);
# seeds are the small meshes of the repository with that byte in front.
seed_meshes() {
  local ext=$1 byte=$2
  find scenes tests -name "*.$ext" -size -200k | while read -r mesh; do
    { printf "\\$byte"; cat "$mesh"; } > "$corpus/obj/$(basename "$mesh").seed"
  done
}
seed_meshes obj 000
seed_meshes stl 001
seed_meshes off 002
seed_meshes ply 003
# The tet fuzzer's format byte: 0 TetGen (.node, a NUL, then .ele), 1 msh, 2 vtk, 3 vtu
# (fuzz_tet.cpp); seeds are the small tet meshes of tests/geometry/data/tet.
tet_data=tests/geometry/data/tet
for node in "$tet_data"/*.node; do
  { printf "\\000"; cat "$node"; printf "\\000"; cat "${node%.node}.ele"; } \
    > "$corpus/tet/$(basename "$node").seed"
done
for pair in msh:001 vtk:002 vtu:003; do
  find "$tet_data" -name "*.${pair%%:*}" -size -100k | while read -r mesh; do
    { printf "\\${pair##*:}"; cat "$mesh"; } > "$corpus/tet/$(basename "$mesh").seed"
  done
done

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp}
# A fixed seed by default, so that a given commit explores the same inputs wherever it runs (how
# far it gets depends on the machine's speed); SOFTPLAN_FUZZ_SEED=0 draws a new seed each run.
seed=${SOFTPLAN_FUZZ_SEED:-1}
for target in scene obj tet; do
  fuzzer=build-fuzz/bin/fuzz_${target/scene/scene_loader}
  echo "fuzz: $fuzzer for ${seconds}s, seed $seed"
  log=build-fuzz/fuzz_$target.log
  touch build-fuzz/started
  if ! "$fuzzer" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -seed="$seed" \
    -artifact_prefix=build-fuzz/crashes/ "$corpus/$target" > "$log" 2>&1; then
    # The finding, where in the code, and the input itself: enough to reproduce it from CI's log.
    grep -E "^==|ERROR|SUMMARY|ALARM|^ +#[0-9]+ .*(softplan|src/|tests/)" "$log" | head -n 40
    find build-fuzz/crashes -type f -newer build-fuzz/started | while read -r artifact; do
      echo "fuzz: input $artifact ($(wc -c < "$artifact") bytes):"
      od -A d -c "$artifact" | head -n 24
    done
    exit 1
  fi
  grep -E "^Done [0-9]+ runs" "$log" || tail -n 2 "$log"
done
echo "fuzz: no crash in $seconds s per target"
