#!/usr/bin/env bash
# bench/run_benchmarks.sh: build (if needed) and run bench_kernels, then the
# LAMMPS peer benchmark if bench/lammps/run_lammps.sh exists, and write
#   bench/results/bench_kernels_<host>_<date>.json   Google Benchmark JSON
#   bench/results/bench_kernels_<host>_<date>.txt    console output (self-check, table)
#   bench/results/lammps_<host>_<date>.csv/.txt      LAMMPS figures (if run)
#   bench/results/summary_<host>.md                  the summary tables (overwritten)
#
# Usage: bench/run_benchmarks.sh [extra Google Benchmark arguments]
# Environment knobs [defaults]:
#   BUILD_DIR [<repo>/build-bm]   configured with Release, MPSQUAKE_INSTALL=OFF if new
#   JOBS [2]                      build parallelism
#   REPS [3]                      --benchmark_repetitions (interleaved at random)
#   MIN_TIME [0.3]                --benchmark_min_time per repetition (seconds)
#   FILTER [.]                    --benchmark_filter
#   LAMMPS [auto]                 0 = skip the LAMMPS run
#   LAMMPS_REPEATS [3]            REPEATS passed to run_lammps.sh
#   RESULTS [<repo>/bench/results] where the results go
#   BASE_JSON []                  an earlier full run: the summary takes the figures of the
#                                 benchmarks this run did not repeat from it
#   NICE []                       nice level of the benchmark runs (e.g. -15 as root on a
#                                 shared machine; applies to this script's own processes)
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
HOST=$(hostname)
STAMP=$(date -u +%Y-%m-%dT%H%M%SZ)
BUILD_DIR=${BUILD_DIR:-$ROOT/build-bm}
JOBS=${JOBS:-2}
REPS=${REPS:-3}
MIN_TIME=${MIN_TIME:-0.3}
FILTER=${FILTER:-.}
LAMMPS=${LAMMPS:-auto}
RESULTS=${RESULTS:-$ROOT/bench/results}
mkdir -p "$RESULTS"

# ---- build ------------------------------------------------------------------
if [[ ! -f $BUILD_DIR/CMakeCache.txt ]]; then
    cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DMPSQUAKE_INSTALL=OFF
fi
cmake --build "$BUILD_DIR" -j "$JOBS" --target bench_kernels
BIN=$BUILD_DIR/bench/bench_kernels

# ---- mpsquake benchmarks ------------------------------------------------------
NAME=bench_kernels_${HOST}_${STAMP}
JSON=$RESULTS/$NAME.json
CMD=("$BIN" "--benchmark_out=$JSON" --benchmark_out_format=json
     "--benchmark_repetitions=$REPS" "--benchmark_min_time=$MIN_TIME"
     --benchmark_enable_random_interleaving=true "--benchmark_filter=$FILTER" "$@")
LOAD0=$(cut -d' ' -f1 /proc/loadavg)
echo "== bench_kernels ($(date -u +%Y-%m-%dT%H:%M:%SZ), load average $LOAD0) =="
if awk -v l="$LOAD0" 'BEGIN{exit !(l > 0.5)}'; then
    echo "WARNING: the machine is not idle (load $LOAD0); figures will be pessimistic, read the 'best' columns"
fi
RUN=()
[[ -n ${NICE:-} ]] && RUN=(nice -n "$NICE")
"${RUN[@]}" "${CMD[@]}" 2>&1 | tee "$RESULTS/$NAME.txt"
LOAD1=$(cut -d' ' -f1 /proc/loadavg)

# ---- LAMMPS peer figures (another helper's script) ------------------------------
LCSV=""
if [[ $LAMMPS != 0 && -x $ROOT/bench/lammps/run_lammps.sh ]]; then
    LCSV=$RESULTS/lammps_${HOST}_${STAMP}.csv
    echo "== LAMMPS peer benchmark =="
    if ! REPEATS=${LAMMPS_REPEATS:-3} "${RUN[@]}" "$ROOT/bench/lammps/run_lammps.sh" "$LCSV" 2>&1 | tee "$RESULTS/lammps_${HOST}_${STAMP}.txt"; then
        echo "WARNING: run_lammps.sh failed; the summary has no LAMMPS figures" >&2
        LCSV=""
    fi
elif [[ $LAMMPS != 0 ]]; then
    echo "note: bench/lammps/run_lammps.sh not found: no LAMMPS figures"
fi
LOAD2=$(cut -d' ' -f1 /proc/loadavg)

# ---- summary --------------------------------------------------------------------
SUMMARY=$RESULTS/summary_${HOST}.md
CMDLINE="bench/run_benchmarks.sh $* (REPS=$REPS MIN_TIME=$MIN_TIME FILTER=$FILTER NICE=${NICE:-}) -> ${RUN[*]} ${CMD[*]}"
python3 "$HERE/summarize.py" ${BASE_JSON:+--json "$BASE_JSON"} --json "$JSON" ${LCSV:+--lammps "$LCSV"} \
    --note "library commit=$(git -C "$ROOT" log -1 --format='%h %s' 2>/dev/null || echo 'not a git checkout')" \
    --command "$CMDLINE" --load-before "$LOAD0" --load-after "$LOAD1${LCSV:+ (after LAMMPS: $LOAD2)}" >"$SUMMARY"
echo "== summary: $SUMMARY =="
cat "$SUMMARY"
