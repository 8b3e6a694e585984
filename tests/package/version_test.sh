#!/usr/bin/env bash
# The version is kept once, in CMakeLists.txt's project(softplan VERSION x.y.z); every place that
# shows it must show that: `softplan --version`, report.json's softplan_version, the CMake
# package's softplanConfigVersion.cmake, the pip metadata setup.py derives (pyproject.toml declares
# the version dynamic and holds no number) and, with PYTHON given, softplan.__version__ of the
# build tree's package. Usage: version_test.sh BUILD_DIR SOURCE_DIR WORK_DIR [PYTHON]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/package_common.sh"
build=$1
source=$2
work=$(fresh_work_dir "$3")
python=${4:-}
failed=0
check() {  # check WHAT ACTUAL
  if [ "$2" = "$version" ]; then
    echo "version_test: $1: $2"
  else
    echo "version_test: $1 is '$2', CMakeLists.txt says '$version'"
    failed=1
  fi
}

version=$(project_version "$source")
[ -n "$version" ] || { echo "version_test: no project(softplan VERSION ...)"; exit 1; }

check "softplan --version" "$("$build/bin/softplan" --version | sed -n 's/^softplan //p')"
"$build/bin/softplan" run "$source/scenes/drop_low_pressure.yaml" --out "$work/run" \
  > "$work/run.log" 2>&1
check "report.json softplan_version" "$(/usr/bin/python3 -c \
  'import json, sys; print(json.load(open(sys.argv[1]))["softplan_version"])' \
  "$work/run/report.json")"
check "softplanConfigVersion.cmake" "$(sed -nE 's/^set\(PACKAGE_VERSION "([^"]*)"\)/\1/p' \
  "$build/softplanConfigVersion.cmake")"
check "setup.py --version (the pip metadata)" "$(cd "$source" &&
  /usr/bin/python3 setup.py --version 2> /dev/null | tail -n 1)"
if grep -nE '^[[:space:]]*version[[:space:]]*=' "$source/pyproject.toml"; then
  echo "version_test: pyproject.toml holds a version of its own"
  failed=1
fi
grep -qE '^dynamic = \["version"\]' "$source/pyproject.toml" ||
  { echo "version_test: pyproject.toml does not declare the version dynamic"; failed=1; }
if [ -n "$python" ]; then
  check "softplan.__version__" "$(cd "$work" && PYTHONPATH="$build/python" "$python" -c \
    'import softplan; print(softplan.__version__)')"
fi
exit "$failed"
