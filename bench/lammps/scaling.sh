#!/usr/bin/env bash
# How the cost per particle-step of a peer code grows with the body on this
# machine: LAMMPS (harmonic bonds, the wave-slope lattice of make_lattice.py,
# serial, 1 core) at D = 8, 4, 2, 1 m (about 4 k, 17 k, 67 k and 270 k
# particles), the steps chosen for about 1.3e8 particle-steps per run, best of
# REPEATS. The reference for mpsquake's own scaling figures (bench_failure
# BM_StepScaling, 5 k to 320 k): a cost that grows here grows from the
# machine's memory, not from a code's layout.
#
# Usage: bench/lammps/scaling.sh [OUT.txt]   (REPEATS [3], LMP [/usr/bin/lmp])
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
OUT=${1:-/dev/stdout}
REPEATS=${REPEATS:-3}
LMP=${LMP:-/usr/bin/lmp}
W=$(mktemp -d "${TMPDIR:-/tmp}/mpsquake-lammps-scaling.XXXXXX")
trap 'rm -rf "$W"' EXIT
command -v "$LMP" >/dev/null || { echo "error: $LMP not found (apt-get install -y lammps)" >&2; exit 1; }
{
  echo "# LAMMPS serial (OMP_NUM_THREADS=1), harmonic bonds on the wave-slope lattice; $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "# host $(hostname), $(nproc) CPUs, $(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -n1); loadavg $(cut -d' ' -f1 /proc/loadavg)"
  printf '%-5s %8s %7s %12s %14s\n' D atoms steps best_loop_s ns_per_pstep
  for D in 8 4 2 1; do
    /usr/bin/python3 "$HERE/make_lattice.py" --D "$D" -o "$W/d$D.data" --params "$W/d$D.in" >/dev/null
    atoms=$(sed -n 's/^\([0-9]*\) atoms$/\1/p' "$W/d$D.data" | head -n1)
    steps=$(( 130000000 / atoms ))
    best=
    for ((r = 1; r <= REPEATS; r++)); do
      env OMP_NUM_THREADS=1 "$LMP" -nocite -screen none -log "$W/log" -in "$HERE/in.harmonic" \
        -var data "$W/d$D.data" -var params "$W/d$D.in" -var nsteps "$steps" >/dev/null 2>&1
      t=$(sed -n 's/^Loop time of \([0-9.eE+-]*\) on.*/\1/p' "$W/log")
      if [[ -z $best ]] || awk -v a="$t" -v b="$best" 'BEGIN{exit !(a < b)}'; then best=$t; fi
    done
    printf '%-5s %8s %7s %12s %14.1f\n' "$D" "$atoms" "$steps" "$best" "$(awk -v t="$best" -v a="$atoms" -v s="$steps" 'BEGIN{print t / (a * s) * 1e9}')"
  done
} | tee "$OUT"
