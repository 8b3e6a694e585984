#!/usr/bin/env bash
# Installs the build into a fresh prefix, then builds tests/package/consumer.cpp against it twice
# — a CMake project using find_package(softplan), and a plain compiler line using pkg-config —
# and runs both on a shipped scene; with PYTHON given, also imports the installed Python package
# and runs the scene from it. Usage: consumer_test.sh BUILD_DIR SOURCE_DIR WORK_DIR [PYTHON]
set -euo pipefail
build=$1
source=$2
work=$3
python=${4:-}
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
scene="$prefix/share/softplan/scenes/narrow_gap.yaml"
find "$prefix" -path '*/cmake/softplan/softplanConfig.cmake' | grep -q .
test -f "$prefix/include/softplan/run/run.hpp"
test -x "$prefix/bin/softplan"

echo "== find_package(softplan) from $prefix"
cmake -S "$source/tests/package" -B "$work/cmake-build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/cmake-build" > "$work/build.log"
"$work/cmake-build/consumer" "$scene"

echo "== pkg-config softplan"
pc_dir=$(dirname "$(find "$prefix" -name softplan.pc | head -1)")
export PKG_CONFIG_PATH="$pc_dir${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
pkg-config --exists --print-errors softplan
# shellcheck disable=SC2046
c++ -O2 -o "$work/consumer-pc" "$source/tests/package/consumer.cpp" \
  $(pkg-config --cflags softplan) $(pkg-config --static --libs softplan)
"$work/consumer-pc" "$scene"

if [ -n "$python" ]; then
  echo "== import softplan from $prefix"
  package=$(find "$prefix" -path '*/softplan/__init__.py' | head -1)
  test -n "$package"
  PYTHONPATH=$(dirname "$(dirname "$package")") "$python" -c "
import softplan, sys
assert softplan.__file__.startswith('$prefix'), softplan.__file__
r = softplan.run(softplan.load_scene('$scene'))
print(f'python: {r.outcome} after {r.report[\"steps\"]} steps')
sys.exit(0 if r.success else 1)"
fi
echo "consumer_test: the consumers built against the installed prefix and ran"
