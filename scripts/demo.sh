#!/usr/bin/env bash
# Installs dependencies, builds softplan and runs the flagship demo.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release
build/bin/softplan validate scenes/*.yaml
