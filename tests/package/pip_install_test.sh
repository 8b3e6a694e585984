#!/usr/bin/env bash
# What a Python user does, offline: a fresh venv on Debian's interpreter with its site-packages
# (numpy, setuptools, wheel, pybind11's headers from Debian), `pip install --no-build-isolation
# SOURCE`, then a run of a shipped scene from a folder outside the source, the pip metadata
# (version from CMakeLists.txt, licence), and `pip uninstall`, after which the import must fail.
# Prints this build's ccache statistics: the module's build reuses the main
# build's objects when the flags match (SOFTPLAN_CMAKE_ARGS, e.g. -DSOFTPLAN_WERROR=ON as the ci
# preset has). Usage: pip_install_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/package_common.sh"
source=$(cd "$1" && pwd -P)
work=$(fresh_work_dir "$2")
version=$(project_version "$source")

/usr/bin/python3 -m venv --system-site-packages "$work/venv"
py="$work/venv/bin/python"
# This build's own ccache counters (the cache may be shared with other builds).
export CCACHE_STATSLOG="$work/ccache-stats.log"
start=$SECONDS
if ! "$py" -m pip install --no-build-isolation --no-deps --no-index "$source" \
    > "$work/pip-install.log" 2>&1; then
  tail -n 60 "$work/pip-install.log"
  echo "pip_install_test: pip install failed (log: $work/pip-install.log)"
  exit 1
fi
echo "pip_install_test: pip install took $((SECONDS - start)) s"
if command -v ccache > /dev/null && [ -f "$CCACHE_STATSLOG" ]; then
  echo "pip_install_test: ccache of this build:"
  ccache --show-log-stats | grep -iE 'hits|misses|cacheable' || true
fi

mkdir "$work/elsewhere"
cd "$work/elsewhere"
"$py" - "$source/scenes/narrow_gap.yaml" "$version" <<'PY'
import pathlib
import sys

import softplan

scene, version = sys.argv[1:]
module = pathlib.Path(softplan.__file__).resolve()
assert module.is_relative_to(pathlib.Path(sys.prefix).resolve()), f"not the venv's: {module}"
assert softplan.__version__ == version, (softplan.__version__, version)
result = softplan.run(softplan.load_scene(scene), seed=1)
assert result.success, result.report["outcome"]
assert result.report["softplan_version"] == version
print(f"pip_install_test: {module.parent}: softplan {softplan.__version__},"
      f" narrow_gap {result.outcome} in {result.report['steps']} steps")
PY

show=$("$py" -m pip show softplan)
grep -qx "Version: $version" <<< "$show" || { echo "$show"; echo "pip_install_test: pip show: no Version: $version"; exit 1; }
grep -qx "License: MIT" <<< "$show" || { echo "$show"; echo "pip_install_test: pip show: no License: MIT"; exit 1; }
# The listing is read whole first: grep -q stops at its first match and would break pip's pipe.
files=$("$py" -m pip show -f softplan)
grep -qE 'softplan/_softplan\..*\.so$' <<< "$files" ||
  { echo "pip_install_test: the extension module is not among the installed files"; exit 1; }

"$py" -m pip uninstall -y softplan > "$work/pip-uninstall.log"
if "$py" -c "import softplan" 2> /dev/null; then
  echo "pip_install_test: softplan still imports after pip uninstall"
  exit 1
fi
echo "pip_install_test: installed, ran, uninstalled"
