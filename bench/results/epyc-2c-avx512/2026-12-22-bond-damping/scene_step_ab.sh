#!/bin/sh
# BM_SceneStep (the wave-slope step at D = 2 m, 1 thread, double) alternated
# between the base build ($1) and this branch's ($2), $3 rounds (default 3);
# JSON into $4 (default /tmp/scene_step_ab). The base has no damping-bond.
BASE=$1; NEW=$2; ROUNDS=${3:-3}; OUT=${4:-/tmp/scene_step_ab}
mkdir -p "$OUT"
for r in $(seq 1 "$ROUNDS"); do
  for who in base new; do
    if [ "$who" = base ]; then exe=$BASE/bench/bench_kernels; f='BM_SceneStep/(elastic|damping)/double/1$';
    else exe=$NEW/bench/bench_kernels; f='BM_SceneStep/(elastic|damping|damping-bond)/double/1$'; fi
    "$exe" --skip_selfcheck --benchmark_filter="$f" --benchmark_repetitions=3 --benchmark_min_time=0.3 \
      --benchmark_out="$OUT/$who-$r.json" --benchmark_out_format=json > /dev/null 2>&1
  done
done
/usr/bin/python3 - "$OUT" "$ROUNDS" <<'PY'
import json, sys, statistics as st
out, rounds = sys.argv[1], int(sys.argv[2])
def best(path):
    d = json.load(open(path)); r = {}
    for b in d["benchmarks"]:
        if b.get("run_type") == "aggregate": continue
        n = b["run_name"]; r[n] = max(r.get(n, 0), b["particle_steps_per_second"])
    return r
rows = {}
for k in range(1, rounds + 1):
    for who in ("base", "new"):
        for n, v in best(f"{out}/{who}-{k}.json").items():
            rows.setdefault((who, n.split("/")[1]), []).append(v)
print("build  variant        median Mparticle-steps/s  rounds")
for (who, v), xs in sorted(rows.items()):
    print(f"{who:5s}  {v:13s}  {st.median(xs)/1e6:8.2f}  " + " ".join(f"{x/1e6:.2f}" for x in xs))
el = st.median(rows[("new", "elastic")])
for v in ("damping", "damping-bond"):
    print(f"new {v} / new elastic: {st.median(rows[('new', v)]) / el:.3f}")
print(f"new damping / base damping (median of per-round ratios): "
      f"{st.median([a / b for a, b in zip(rows[('new','damping')], rows[('base','damping')])]):.3f}")
print(f"new damping-bond / new damping (median of per-round ratios): "
      f"{st.median([a / b for a, b in zip(rows[('new','damping-bond')], rows[('new','damping')])]):.3f}")
PY
