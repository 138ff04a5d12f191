#!/bin/bash
# A/B rounds: base (eccc678) and new (graph), alternating which goes first.
# usage: ab_rounds.sh OUTDIR ROUNDS (sitting 1: 13 rounds, sitting 4: 6)
out=${1:-/tmp/ab_raw}; mkdir -p $out
for r in $(seq 1 ${2:-6}); do
  if [ $((r % 2)) -eq 1 ]; then order="base new"; else order="new base"; fi
  for v in $order; do
    if [ $v = base ]; then d=/work/wt-graph-base; else d=/work/wt-graph; fi
    $d/build/release/bench/bench_kernels --skip_selfcheck --benchmark_filter='BM_ElasticStep/double/' --benchmark_repetitions=3 \
      --benchmark_out=$out/kernels_${v}_r$r.json --benchmark_out_format=json > $out/kernels_${v}_r$r.txt 2>&1
  done
  for v in $order; do
    if [ $v = base ]; then d=/work/wt-graph-base; else d=/work/wt-graph; fi
    $d/build/release/bench/bench_failure --benchmark_filter='BM_StepScaling/failing/.*' --benchmark_repetitions=1 \
      --benchmark_out=$out/failure_${v}_r$r.json --benchmark_out_format=json > $out/failure_${v}_r$r.txt 2>&1
  done
  echo "round $r done $(date +%T) load $(cut -d' ' -f1-3 /proc/loadavg)" >> $out/progress.txt
done
echo finished >> $out/progress.txt
