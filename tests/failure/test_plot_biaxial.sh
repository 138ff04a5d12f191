#!/bin/bash
# tests/failure/test_plot_biaxial.sh MPSQUAKE SOURCE_DIR: `mpsquake run
# cases/biaxial.toml` on a 10 x 20 specimen with its plots: biaxial.csv has
# the documented header and a row per sample, the printed line names q_peak,
# and scripts/plot_biaxial.py (run by the program) wrote biaxial.png and the
# two shear-band pictures as PNGs; plot_biaxial.py refuses a folder without
# biaxial.csv with a message.
set -euo pipefail
exe=${1:?usage: test_plot_biaxial.sh MPSQUAKE SOURCE_DIR}
src=${2:?usage: test_plot_biaxial.sh MPSQUAKE SOURCE_DIR}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mpsquake-plot-biaxial.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
out=$("$exe" run "$src/cases/biaxial.toml" --out "$tmp/r" --threads 1 --set lattice.D=0.2 \
      --set output.snapshot_dt_s=0.05 2>/dev/null)
echo "$out" | grep -q "^biaxial: sigma3 100 kPa, q_peak [0-9.]* kPa at axial strain" ||
  { echo "no biaxial line in: $out"; exit 1; }
head -1 "$tmp/r/biaxial.csv" | grep -qx "t_s,axial_strain,volumetric_strain,volumetric_strain_shear,sigma1_Pa,sigma1_bottom_Pa,sigma3_Pa,q_Pa,width_m,height_m,kinetic_J_per_m,work_J_per_m,kinetic_over_work,broken_bonds,inner_sxx_Pa,inner_syy_Pa" ||
  { echo "biaxial.csv header: $(head -1 "$tmp/r/biaxial.csv")"; exit 1; }
rows=$(($(wc -l < "$tmp/r/biaxial.csv") - 1))
[ "$rows" -gt 100 ] || { echo "biaxial.csv: $rows rows"; exit 1; }
for f in biaxial.png biaxial_band.png biaxial_band_peak.png; do
  [ -s "$tmp/r/$f" ] || { echo "$f missing or empty"; exit 1; }
  [ "$(head -c 4 "$tmp/r/$f" | tail -c 3)" = "PNG" ] || { echo "$f is not a PNG"; exit 1; }
done
mkdir "$tmp/empty"
if msg=$(/usr/bin/python3 "$src/scripts/plot_biaxial.py" "$tmp/empty" 2>&1); then
  echo "plot_biaxial.py accepted a folder without biaxial.csv"; exit 1
fi
echo "$msg" | grep -q "biaxial.csv: not found" || { echo "message: $msg"; exit 1; }
echo "ok"
