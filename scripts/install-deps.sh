#!/usr/bin/env bash
# Installs the Debian 12 packages softplan builds and tests with. Idempotent: packages already
# present are skipped, so a second run costs one dpkg query.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libyaml-cpp-dev libtinyobjloader-dev libassimp-dev libcli11-dev libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libbullet-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libosmesa6-dev libegl-dev libegl-mesa0 libpng-dev libfreetype-dev fonts-dejavu-core
  nlohmann-json3-dev
  clang-14 libclang-rt-14-dev clang-tidy-14
  gnuplot-nox doxygen
  ompl-demos slurm-wlm munge
  libjs-three libtinygltf-dev chromium
  ffmpeg
  python3 python3-jsonschema python3-dev python3-numpy python3-pytest python3-matplotlib pybind11-dev
  python3-mypy
  python3-venv python3-setuptools python3-wheel python3-build git
  python3-vtk9
  # The TetGen command (0.6 MB), run by the tet-mesh tests; gmsh is large and stays optional.
  tetgen
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
