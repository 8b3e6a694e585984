#!/usr/bin/env bash
# `python3 -m build --no-isolation` (Debian's python3-build, offline) makes an sdist and, from it,
# a wheel: the sdist must hold everything the CMake build of the module needs (the wheel is
# built from an unpacked copy of it, no git checkout: report.json's build.revision is "unknown"),
# the wheel the extension, the Python files and the licence. The wheel is then installed into a
# fresh venv and runs a shipped scene. Usage: build_sdist_wheel_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/package_common.sh"
source=$(cd "$1" && pwd -P)
work=$(fresh_work_dir "$2")
version=$(project_version "$source")
export CCACHE_STATSLOG="$work/ccache-stats.log"

start=$SECONDS
if ! /usr/bin/python3 -m build --no-isolation --outdir "$work/dist" "$source" \
    > "$work/build.log" 2>&1; then
  tail -n 60 "$work/build.log"
  echo "build_sdist_wheel_test: python3 -m build failed (log: $work/build.log)"
  exit 1
fi
echo "build_sdist_wheel_test: sdist and wheel took $((SECONDS - start)) s"
if command -v ccache > /dev/null && [ -f "$CCACHE_STATSLOG" ]; then
  ccache --show-log-stats | grep -iE 'hits|misses' || true
fi

sdist="$work/dist/softplan-$version.tar.gz"
wheel=$(find "$work/dist" -name "softplan-$version-*.whl" | head -n 1)
test -f "$sdist" || { ls "$work/dist"; echo "build_sdist_wheel_test: no $sdist"; exit 1; }
test -n "$wheel" || { ls "$work/dist"; echo "build_sdist_wheel_test: no wheel"; exit 1; }

/usr/bin/python3 - "$sdist" "$wheel" "$version" <<'PY'
import sys
import tarfile
import zipfile

sdist, wheel, version = sys.argv[1:]
top = f"softplan-{version}/"
names = {n[len(top):] for n in tarfile.open(sdist).getnames() if n.startswith(top)}
needed = ["CMakeLists.txt", "pyproject.toml", "setup.py", "LICENSE", "README.md",
          "cmake/Dependencies.cmake", "cmake/SourceRevision.cmake", "include/softplan/softplan.hpp",
          "src/python/CMakeLists.txt", "src/python/softplan/__init__.py", "render/CMakeLists.txt",
          "bench/harness/CMakeLists.txt", "scenes/narrow_gap.yaml"]
missing = [n for n in needed if n not in names]
assert not missing, f"the sdist lacks {missing}"
stray = sorted(n for n in names if n.startswith(("build", ".git", "tests/")))
assert not stray, f"the sdist holds build output, git or tests: {stray[:5]}"
files = zipfile.ZipFile(wheel).namelist()
assert any(n.startswith("softplan/_softplan.") and n.endswith(".so") for n in files), files
assert "softplan/__init__.py" in files, files
assert f"softplan-{version}.dist-info/LICENSE" in files, files
print(f"build_sdist_wheel_test: sdist {len(names)} files, wheel {len(files)} files")
PY

/usr/bin/python3 -m venv --system-site-packages "$work/venv"
"$work/venv/bin/python" -m pip install --no-deps --no-index "$wheel" > "$work/pip-install.log"
mkdir "$work/elsewhere"
cd "$work/elsewhere"
"$work/venv/bin/python" - "$source/scenes/narrow_gap.yaml" "$version" <<'PY'
import sys

import softplan

scene, version = sys.argv[1:]
assert softplan.__version__ == version, (softplan.__version__, version)
result = softplan.run(softplan.load_scene(scene), seed=1)
assert result.success, result.report["outcome"]
assert result.report["build"]["revision"] == "unknown", result.report["build"]
print(f"build_sdist_wheel_test: the wheel's softplan {version} ran narrow_gap: {result.outcome}")
PY
