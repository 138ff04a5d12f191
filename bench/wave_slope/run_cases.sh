#!/usr/bin/env bash
# The wave-slope case against finite elements (issue 3, like the seed's Fig. 3):
#  (a) the 5 %-damping variant (cases/wave-slope-uniform5.toml) at D
#      (default 2 m) against the FEM reference of the same case
#      (tests/data/refs/, plane-strain Q4; h = 1 m by default, the one to
#      judge against; REF=tests/data/refs/wave-slope-uniform5_fem-h2.csv for
#      the 2 m mesh that the records up to 2026-12-17 used): NRMSE and peak
#      ratio at every receiver, plot of the slope top (and all receivers);
#  (b) the layered case (7 / 3 / 3 %) run and plotted alone (its FEM
#      reference is held back; the uniform5 reference is not its reference).
# Results: OUT, default bench/results/<machine>/<date>-wave-slope-fem/
# (machine: MACHINE, default the host name; tables, JSON, PNG; the run
# directories under runs/ are ignored by git).
#   [REF=...] [OUT=...] [MACHINE=...] bash bench/wave_slope/run_cases.sh [D] [threads]
set -euo pipefail
cd "$(dirname "$0")/../.."
D=${1:-2}
T=${2:-2}
OUT=${OUT:-bench/results/${MACHINE:-$(hostname)}/$(date -u +%F)-wave-slope-fem}
EXE=./build/release/sim/mpsquake
REF=${REF:-tests/data/refs/wave-slope-uniform5_fem-h1.csv}
H=$(basename "$REF" .csv); H=${H##*_fem-h}   # element size of the reference, m
mkdir -p "$OUT/runs"
{
  echo "# machine: $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) cores), $(date -u +%FT%TZ)"
  echo "# revision: $(git describe --always --dirty)"
} > "$OUT/machine_D${D}.txt"
$EXE run cases/wave-slope-uniform5.toml --out "$OUT/runs/uniform5_D$D" --overwrite --set lattice.D=$D --threads $T \
  | tee "$OUT/uniform5_D${D}_run.txt"
/usr/bin/python3 bench/compare/compare_receivers.py "$OUT/runs/uniform5_D$D/receivers.csv" "$REF" \
  --labels "MPS D=$D m" "FEM Q4 h=$H m" --plot "$OUT/uniform5_D${D}_slope_top.png" \
  --json "$OUT/uniform5_D${D}_vs_fem.json" | tee "$OUT/uniform5_D${D}_vs_fem.txt"
/usr/bin/python3 bench/compare/compare_receivers.py "$OUT/runs/uniform5_D$D/receivers.csv" "$REF" \
  --labels "MPS D=$D m" "FEM Q4 h=$H m" --plot-all --plot "$OUT/uniform5_D${D}_all.png" >/dev/null
$EXE run cases/wave-slope.toml --out "$OUT/runs/layered_D$D" --overwrite --set lattice.D=$D --threads $T \
  | tee "$OUT/layered_D${D}_run.txt"
cp "$OUT/runs/layered_D$D/receivers.png" "$OUT/layered_D${D}_receivers.png" 2>/dev/null || true
