#!/usr/bin/env bash
# Peer benchmark: LAMMPS harmonic-bond solid on the mpsquake "wave-slope"
# lattice.  Prints particle-steps/s for 1 and 2 cores and appends one CSV row
# per configuration to the output file.
#
# Usage: bench/lammps/run_lammps.sh [OUTPUT.csv]
#   OUTPUT.csv  default: <repo>/bench/results/<hostname>/<date>-lammps/lammps_<hostname>.csv
#               (created with a header if new; rows are appended)
# Environment knobs (defaults in brackets):
#   NSTEPS [2000]   timed steps per run
#   REPEATS [3]     runs per configuration; best and median are reported
#   D [2]           lattice spacing in metres
#   LMP [/usr/bin/lmp]  MPIRUN [mpirun]  PYTHON [/usr/bin/python3]
#   BUILD_DIR [a fresh mktemp -d under ${TMPDIR:-/tmp}]  data file and logs
#   KEEP_BUILD [0]  1 = keep BUILD_DIR (it is kept anyway if BUILD_DIR is given)
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
HOST=$(hostname)
OUT=${1:-$ROOT/bench/results/${HOST}/$(date -u +%F)-lammps/lammps_${HOST}.csv}
NSTEPS=${NSTEPS:-2000}
REPEATS=${REPEATS:-3}
D=${D:-2}
LMP=${LMP:-/usr/bin/lmp}
MPIRUN=${MPIRUN:-mpirun}
PYTHON=${PYTHON:-/usr/bin/python3}

if [[ -n "${BUILD_DIR:-}" ]]; then
    mkdir -p "$BUILD_DIR"; KEEP_BUILD=1
else
    BUILD_DIR=$(mktemp -d "${TMPDIR:-/tmp}/mpsquake-bench-lammps.XXXXXX")
fi
if [[ "${KEEP_BUILD:-0}" != 1 ]]; then trap 'rm -rf "$BUILD_DIR"' EXIT; fi

command -v "$LMP" >/dev/null || { echo "error: $LMP not found (apt-get install -y lammps)" >&2; exit 1; }

# ---- machine / build description --------------------------------------
CPU=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -n1)
NCPU=$(nproc)
AVX512=no; grep -qw avx512f /proc/cpuinfo && AVX512=yes
LMP_HELP=$("$LMP" -h 2>/dev/null || true)
LMP_VERSION=$(printf '%s\n' "$LMP_HELP" | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -n1)
LMP_PKG=$(dpkg-query -W -f='${Version}' lammps 2>/dev/null || echo unknown)
PACKAGES=$(printf '%s\n' "$LMP_HELP" | sed -n '/^Installed packages:/,/^List of individual/p' | sed '1d;$d' | tr -s ' \n' ' ' | sed 's/^ //;s/ $//')
has_pkg() { [[ " $PACKAGES " == *" $1 "* ]]; }
MPI_LINE=$(printf '%s\n' "$LMP_HELP" | sed -n 's/^MPI v/MPI v/p' | head -n1)

echo "== LAMMPS peer benchmark (mpsquake wave-slope lattice, harmonic bonds) =="
echo "date      : $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "host      : $HOST, $NCPU CPUs, model: $CPU, avx512f: $AVX512"
echo "LAMMPS    : $LMP_VERSION (Debian package $LMP_PKG)"
echo "MPI       : ${MPI_LINE:-none}"
echo "packages  : $PACKAGES"
echo "build dir : $BUILD_DIR"
LOAD0=$(cut -d' ' -f1 /proc/loadavg)
echo "loadavg   : $LOAD0 (1 min, before the runs)"
if awk -v l="$LOAD0" 'BEGIN{exit !(l > 0.5)}'; then
    echo "WARNING   : the machine is not idle; figures will be pessimistic (best-of-$REPEATS helps a little)"
fi

# ---- input ---------------------------------------------------------------
DATA=$BUILD_DIR/wave_slope.data
PARAMS=$BUILD_DIR/wave_slope_params.in
"$PYTHON" "$HERE/make_lattice.py" --D "$D" -o "$DATA" --params "$PARAMS" | tee "$BUILD_DIR/make_lattice.txt"
NBONDS=$(sed -n 's/^\([0-9]*\) bonds$/\1/p' "$DATA" | head -n1)

# ---- configurations ------------------------------------------------------
MPI_ROOT_FLAG=()
[[ $(id -u) == 0 ]] && MPI_ROOT_FLAG=(--allow-run-as-root)
have_mpirun=no
if command -v "$MPIRUN" >/dev/null && [[ -n "$MPI_LINE" ]]; then have_mpirun=yes; fi

NAMES=(); CMDS=()
add_cfg() { NAMES+=("$1"); CMDS+=("$2"); }
add_cfg serial "env OMP_NUM_THREADS=1 $LMP"
if has_pkg OPENMP; then
    add_cfg omp1 "env OMP_NUM_THREADS=1 $LMP -sf omp -pk omp 1"
    add_cfg omp2 "env OMP_NUM_THREADS=2 $LMP -sf omp -pk omp 2"
else
    echo "note      : OPENMP package not in this LAMMPS build -> omp configurations skipped"
    echo "            ('-sf omp' aborts with: Using suffix omp without OPENMP package installed)"
fi
if [[ $have_mpirun == yes && $NCPU -ge 2 ]]; then
    add_cfg mpi2 "$MPIRUN ${MPI_ROOT_FLAG[*]} -np 2 --bind-to core -x OMP_NUM_THREADS=1 $LMP"
else
    echo "note      : no usable mpirun / MPI build or <2 CPUs -> mpi2 skipped"
fi

# ---- runs (configurations interleaved so machine drift hits all alike) -----
declare -A TIMES PROCS THREADS ATOMS STEPS
for ((rep = 1; rep <= REPEATS; rep++)); do
    for k in "${!NAMES[@]}"; do
        name=${NAMES[$k]}
        log=$BUILD_DIR/log.$name.$rep
        # shellcheck disable=SC2086
        if ! ${CMDS[$k]} -nocite -screen none -log "$log" -in "$HERE/in.harmonic" \
                -var data "$DATA" -var params "$PARAMS" -var nsteps "$NSTEPS" >"$log.out" 2>&1; then
            echo "error: configuration $name failed; tail of its log:" >&2
            tail -n 15 "$log" "$log.out" >&2 || true
            exit 1
        fi
        # Loop time of X on P procs for N steps with M atoms
        read -r t p n m < <(sed -n 's/^Loop time of \([0-9.eE+-]*\) on \([0-9]*\) procs for \([0-9]*\) steps with \([0-9]*\) atoms.*/\1 \2 \3 \4/p' "$log")
        th=$(sed -n 's/.*MPI tasks x \([0-9]*\) OpenMP threads.*/\1/p' "$log" | tail -n1)
        TIMES[$name]="${TIMES[$name]:-} $t"; PROCS[$name]=$p; STEPS[$name]=$n; ATOMS[$name]=$m
        THREADS[$name]=${th:-1}
        printf '  run %d/%d %-7s loop %8.3f s\n' "$rep" "$REPEATS" "$name" "$t"
    done
done

# ---- report --------------------------------------------------------------
mkdir -p "$(dirname "$OUT")"
if [[ ! -s "$OUT" ]]; then
    echo "date_utc,loadavg_start,loadavg_end,host,cpu_model,ncpu,avx512f,lammps_version,lammps_debian_pkg,config,mpi_tasks,omp_threads,atoms,bonds,steps,repeats,loop_time_best_s,loop_time_median_s,particle_steps_per_s_best,particle_steps_per_s_median,bond_steps_per_s_best" >"$OUT"
fi
NOW=$(date -u +%Y-%m-%dT%H:%M:%SZ)
LOAD1=$(cut -d' ' -f1 /proc/loadavg)
echo
printf '%-7s %5s %7s %7s %6s %10s %10s %16s %16s %8s\n' config ranks threads atoms steps best_s median_s pstep/s_best pstep/s_median speedup
base=""
for name in "${NAMES[@]}"; do
    # shellcheck disable=SC2086  # word splitting of the time list is intended
    stats=$(printf '%s\n' ${TIMES[$name]} | sort -g | awk '{a[NR]=$1} END{med=(NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2; print a[1], med}')
    read -r best med <<<"$stats"
    m=${ATOMS[$name]}; n=${STEPS[$name]}
    ps_best=$(awk -v m="$m" -v n="$n" -v t="$best" 'BEGIN{printf "%.4e", m*n/t}')
    ps_med=$(awk -v m="$m" -v n="$n" -v t="$med" 'BEGIN{printf "%.4e", m*n/t}')
    bs_best=$(awk -v b="$NBONDS" -v n="$n" -v t="$best" 'BEGIN{printf "%.4e", b*n/t}')
    [[ -z "$base" ]] && base=$best
    sp=$(awk -v a="$base" -v b="$best" 'BEGIN{printf "%.2f", a/b}')
    printf '%-7s %5s %7s %7s %6s %10.3f %10.3f %16s %16s %8s\n' "$name" "${PROCS[$name]}" "${THREADS[$name]}" "$m" "$n" "$best" "$med" "$ps_best" "$ps_med" "$sp"
    echo "$NOW,$LOAD0,$LOAD1,$HOST,\"$CPU\",$NCPU,$AVX512,\"$LMP_VERSION\",$LMP_PKG,$name,${PROCS[$name]},${THREADS[$name]},$m,$NBONDS,$n,$REPEATS,$best,$med,$ps_best,$ps_med,$bs_best" >>"$OUT"
done
echo
echo "particle-steps/s = atoms * steps / loop time; speedup = best serial / best config"
echo "loadavg   : $LOAD0 before, $LOAD1 after (1 min)"
echo "results appended to $OUT"
