"""Builds the softplan wheel: the extension module softplan._softplan comes from the project's
CMake build (target softplan_python and the static libraries it links, Release, nothing else),
the pure-Python files from src/python/softplan. The version is read from CMakeLists.txt.

Environment: SOFTPLAN_BUILD_JOBS (default 2) parallel compile jobs; SOFTPLAN_CMAKE_ARGS extra
CMake arguments (CI passes -DSOFTPLAN_WERROR=ON so that ccache finds the main build's objects);
SOFTPLAN_PYTHON_BUILD_DIR the CMake build folder (default: build-python beside this file).
"""
import glob
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent
# One level below the source, like the presets' build/: ccache (CCACHE_BASEDIR=ROOT) then sees the
# same relative paths and flags as the main build and reuses its objects.
BUILD_DIR = pathlib.Path(os.environ.get("SOFTPLAN_PYTHON_BUILD_DIR", ROOT / "build-python"))


def cmake_version():
    """MAJOR.MINOR.PATCH of project(softplan VERSION ...), the one place the version is kept."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    found = re.search(r"project\(\s*softplan\s+VERSION\s+([0-9]+\.[0-9]+\.[0-9]+)", text)
    if not found:
        raise RuntimeError(f"{ROOT / 'CMakeLists.txt'}: no project(softplan VERSION x.y.z)")
    return found.group(1)


def cmake_configure_command():
    # Debian's interpreter behind a venv: its headers are the module's, and the cache stays the
    # same whichever venv builds.
    python = getattr(sys, "_base_executable", sys.executable)
    command = ["cmake", "-S", str(ROOT), "-B", str(BUILD_DIR), "-DCMAKE_BUILD_TYPE=Release",
               "-DSOFTPLAN_BUILD_TESTS=OFF", "-DSOFTPLAN_BUILD_BENCHMARKS=OFF",
               "-DSOFTPLAN_BUILD_PYTHON=ON", f"-DSOFTPLAN_PYTHON={python}"]
    if shutil.which("ninja") and not (BUILD_DIR / "CMakeCache.txt").exists():
        command += ["-G", "Ninja"]
    return command + shlex.split(os.environ.get("SOFTPLAN_CMAKE_ARGS", ""))


class CMakeBuildExt(build_ext):
    """Runs CMake instead of compiling the extension's sources itself."""

    def build_extension(self, ext):
        env = dict(os.environ, CCACHE_BASEDIR=str(ROOT))
        jobs = os.environ.get("SOFTPLAN_BUILD_JOBS", "2")
        subprocess.run(cmake_configure_command(), check=True, env=env)
        subprocess.run(["cmake", "--build", str(BUILD_DIR), "--target", "softplan_python",
                        "--parallel", jobs], check=True, env=env)
        built = glob.glob(str(BUILD_DIR / "python" / "softplan" / "_softplan*.so"))
        if len(built) != 1:
            raise RuntimeError(f"expected one _softplan*.so in {BUILD_DIR}/python/softplan: {built}")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    version=cmake_version(),
    ext_modules=[Extension("softplan._softplan", sources=[])],
    cmdclass={"build_ext": CMakeBuildExt},
    # setuptools' own build folder inside CMake's, not the presets' build/.
    options={"build": {"build_base": str(BUILD_DIR / "setuptools")}},
)
