#!/usr/bin/env bash
# The Python examples run and write their plots (CTest python_examples), at
# small sizes: the calibration with a coarse tolerance, the fragility curve
# with 2 records at 3 levels.   run_examples.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work"
/usr/bin/python3 "$src/examples/python/calibrate_cohesion.py" --D 2.5 --xtol 0.2 --out cohesion.png | tee cohesion.log
grep -q "^c = .* kPa (brentq" cohesion.log || { echo "FAIL: no cohesion found"; exit 1; }
[[ -s cohesion.png ]] || { echo "FAIL: no cohesion.png"; exit 1; }
/usr/bin/python3 "$src/examples/python/calibrate_cohesion.py" --D 2.5 --method optuna --trials 4 --out cohesion-optuna.png | tee optuna.log
grep -q "^c = .* kPa (optuna TPE, 4 trials)" optuna.log || { echo "FAIL: optuna found no cohesion"; exit 1; }
[[ -s cohesion-optuna.png ]] || { echo "FAIL: no cohesion-optuna.png"; exit 1; }
/usr/bin/python3 "$src/examples/python/fragility_curve.py" --D 2.5 --records 2 --pga 2 4 6 --out fragility.png | tee fragility.log
grep -q "^fragility: theta = " fragility.log || { echo "FAIL: no fragility curve"; exit 1; }
[[ -s fragility.png ]] || { echo "FAIL: no fragility.png"; exit 1; }
echo "ok: both examples ran and plotted"
