#!/usr/bin/env bash
# Installs dependencies, builds softplan and runs the flagship demo: a pressurized ball whose rest
# diameter exceeds the gap between two slabs squeezes through it to the goal (scenes/narrow_gap.yaml).
# Output: runs/narrow_gap/{report.json,trajectory.csv,frames/*.png,frames.bin}.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache hits across clones: paths under the checkout are hashed relative to it.
export CCACHE_BASEDIR="$PWD"

bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release
build/bin/softplan validate scenes/*.yaml
build/bin/softplan run scenes/narrow_gap.yaml --out runs/narrow_gap --frames
