#!/usr/bin/env bash
# What the viscous base and the Rayleigh damping cost: the wave-slope case
# at D (default 2 m) for 3.0 s on T threads (default 2), four variants:
#   elastic   no damping, free base (no input: nothing moves, the cost is the same)
#   boundary  viscous base with 2E input, no damping
#   damping   Table-1 damping, free base
#   both      the case as specified
# Prints steps, wall time and particle-steps/s of each; the step count differs
# (damping lowers the stable step), the cost per step is in the rate.
#   bash bench/wave_slope/cost.sh [D] [T] [precision] > bench/results/<machine>/<date>-wave-slope-cost/cost_D2_double.txt
set -euo pipefail
cd "$(dirname "$0")/../.."
D=${1:-2}
T=${2:-2}
P=${3:-double}
EXE=${EXE:-./build/release/sim/mpsquake}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
nodamp=(--set materials.0.damping_percent=0 --set materials.1.damping_percent=0 --set materials.2.damping_percent=0)
# the free-base variants: the scene without its [input.*] tables (inputs need a viscous base)
awk '/^\[input\./{skip=1; next} /^\[/{skip=0} !skip' cases/wave-slope.toml > "$OUT/free.toml"
sed -i 's/^kind = "viscous".*/kind = "free"/' "$OUT/free.toml"
echo "# wave-slope D=$D m, 3.0 s, $T threads, $P; $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) cores); $(date -u +%FT%TZ); $(git describe --always --dirty)"
for v in elastic boundary damping both; do
  args=()
  case $v in
    elastic) args=("${nodamp[@]}"); scene=$OUT/free.toml ;;
    boundary) args=("${nodamp[@]}"); scene=cases/wave-slope.toml ;;
    damping) args=(); scene=$OUT/free.toml ;;
    both) args=(); scene=cases/wave-slope.toml ;;
  esac
  line=$("$EXE" run "$scene" --out "$OUT/$v" --quiet --no-plots --threads "$T" \
           --set lattice.D="$D" --set "lattice.precision=\"$P\"" "${args[@]}" | head -1)
  echo "$v: $line"
done
