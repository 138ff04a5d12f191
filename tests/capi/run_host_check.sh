#!/usr/bin/env bash
# A host embedding the kernels (examples/c_host.c, fortran_host.f90) against
# `mpsquake run` on the same scene and overrides (CTest c_host_column,
# fortran_host_column): the host drives the base with its own Ricker, the
# program with the scene's; the surface records must be bitwise equal.
#   run_host_check.sh MPSQUAKE HOST WORK_DIR SCENE [key=value ...]
set -euo pipefail
mpsquake=$1 host=$2 work=$3 scene=$4
shift 4
rm -rf "$work" && mkdir -p "$work"
sets=()
for kv in "$@"; do sets+=(--set "$kv"); done
"$mpsquake" run "$scene" --out "$work/cli" --quiet --no-plots "${sets[@]}" > "$work/cli.log" 2>&1 \
  || { cat "$work/cli.log"; echo "FAIL: mpsquake run"; exit 1; }
"$host" "$scene" "$work/host.txt" "$@"
/usr/bin/python3 "$(dirname "$0")/compare_host_record.py" "$work/host.txt" "$work/cli/result.h5"
