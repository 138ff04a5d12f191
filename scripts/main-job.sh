#!/usr/bin/env bash
# Installs what is missing, builds (release preset) and runs the main job on
# its default scene: standing P and S waves in the wave-slope soft ground,
# observed speeds against theory.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
./build/release/sim/mpsquake info
./build/release/sim/mpsquake waves "$@"
