#!/usr/bin/env bash
# Installs what is missing for the program (not the test and benchmark
# packages), builds the mpsquake program alone (release preset, configured
# without the tests, benchmarks and examples: `cmake --preset release` or
# scripts/test-all.sh turns them on again) and runs the main job on its
# default scene: the wave-slope case (cases/wave-slope.toml) at
# D = 4 m (D = 2 m is the reference: pass --set lattice.D=2). Results and
# plots go to results/wave-slope-D<D>/ for the D actually used
# (results/wave-slope-D4/ by default, results/wave-slope-D2/ with
# --set lattice.D=2), unless --out is given. Extra arguments go to
# `mpsquake run`. The default folder is the main job's own: a second main
# job replaces its results (and says so); a folder given with --out that
# holds an earlier run's results is refused unless --overwrite is among them
# (docs/result-files.md).
set -euo pipefail
cd "$(dirname "$0")/.."

# The lattice spacing the run will use: the last lattice.D among the --set
# values (`--set lattice.D=2`, `--set=lattice.D=2`, or a value that follows
# another one after --set, as mpsquake's --set takes several), default 4.
D=""
out_given=0
in_set=0
for arg in "$@"; do
  value=""
  case "$arg" in
    --set) in_set=1; continue ;;
    --set=*) value=${arg#--set=}; in_set=0 ;;
    --out|--out=*) out_given=1; in_set=0; continue ;;
    -*) in_set=0; continue ;;
    *) ((in_set)) && value=$arg ;;
  esac
  if [[ $value =~ ^[[:space:]]*lattice\.D[[:space:]]*=[[:space:]]*(.*[^[:space:]])[[:space:]]*$ ]]; then
    D=${BASH_REMATCH[1]}
  fi
done
args=()
if [[ -z $D ]]; then
  D=4
  args+=(--set lattice.D=4)
fi
# folder name: the number as written in the shortest form (2.0 -> 2, 0.50 -> 0.5)
Dname=$(awk -v d="$D" 'BEGIN { if (d ~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/) printf "%g", d; else print d }')
Dname=${Dname//[^A-Za-z0-9.+-]/_}
if ((!out_given)); then
  # the main job's own folder (git ignores results/): running the main job
  # again replaces its earlier results, and says so; a run still going there
  # is refused (the folder's lock)
  dir="results/wave-slope-D${Dname}"
  args+=(--out "$dir")
  if [[ -e $dir/result.h5 || -e $dir/result.h5.part ]]; then
    echo "main-job: replacing the earlier main job's results in $dir/"
    args+=(--overwrite)
  fi
fi

bash scripts/deps.sh program
cmake --preset release -DMPSQUAKE_BUILD_TESTS=OFF -DMPSQUAKE_BUILD_BENCH=OFF \
      -DMPSQUAKE_BUILD_EXAMPLES=OFF >/dev/null
cmake --build --preset release --target mpsquake
./build/release/sim/mpsquake info
./build/release/sim/mpsquake run cases/wave-slope.toml "${args[@]}" "$@"
