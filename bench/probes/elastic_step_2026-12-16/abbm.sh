#!/bin/bash
# usage: abbm.sh rounds filter reps bin1 bin2 ... ; prints "bin name rate" for every repetition
rounds=$1; filter=$2; reps=$3; shift 3
for r in $(seq $rounds); do for b in "$@"; do
  out=/tmp/hs/abbm_${b}_$r.json
  nice -n -15 ./$b --skip_selfcheck --benchmark_filter="$filter" --benchmark_repetitions=$reps --benchmark_min_time=0.3 --benchmark_enable_random_interleaving=true --benchmark_out=$out --benchmark_out_format=json >/dev/null 2>&1
  python3 - "$b" $out <<'PY'
import json,sys
b=sys.argv[1]; d=json.load(open(sys.argv[2]))
for x in d['benchmarks']:
    if x.get('run_type')=='iteration': print(b, x.get('run_name', x['name']), x['particle_steps_per_second'])
PY
done; done
