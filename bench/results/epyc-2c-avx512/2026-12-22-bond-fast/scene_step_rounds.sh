#!/bin/sh
# BM_SceneStep (the wave-slope step at D = 2 m, 1 thread, double, best isa)
# in $3 alternated rounds (default 3): the base build's bench_kernels ($1,
# damping and damping-bond) and this branch's ($2, also damping-bond-1h),
# in the order base new in odd rounds and new base in even ones. JSON into
# $4 (default /tmp/scene_step_rounds); prints medians and per-round ratios.
BASE=$1; NEW=$2; ROUNDS=${3:-3}; OUT=${4:-/tmp/scene_step_rounds}
mkdir -p "$OUT"
run() {  # who round
  if [ "$1" = base ]; then exe=$BASE; f='BM_SceneStep/(damping|damping-bond)/double/1$';
  else exe=$NEW; f='BM_SceneStep/(damping|damping-bond|damping-bond-1h)/double/1$'; fi
  "$exe" --skip_selfcheck --benchmark_filter="$f" --benchmark_repetitions=3 --benchmark_min_time=0.3 \
    --benchmark_out="$OUT/$1-$2.json" --benchmark_out_format=json > /dev/null 2>&1
}
for r in $(seq 1 "$ROUNDS"); do
  if [ $((r % 2)) = 1 ]; then run base "$r"; run new "$r"; else run new "$r"; run base "$r"; fi
done
/usr/bin/python3 - "$OUT" "$ROUNDS" <<'PY'
import json, sys, statistics as st
out, rounds = sys.argv[1], int(sys.argv[2])
def best(path):
    d = json.load(open(path)); r = {}
    for b in d["benchmarks"]:
        if b.get("run_type") == "aggregate": continue
        n = b["run_name"].split("/")[1]
        r[n] = max(r.get(n, 0), b["particle_steps_per_second"])
        if "full_tiles" in b: r[n + " full_tiles"] = b["full_tiles"]
    return r
rows = {}
for k in range(1, rounds + 1):
    for who in ("base", "new"):
        for n, v in best(f"{out}/{who}-{k}.json").items():
            rows.setdefault((who, n), []).append(v)
print("build  variant            median Mparticle-steps/s  rounds (best of 3 repetitions each)")
for (who, v), xs in sorted(rows.items()):
    if v.endswith("full_tiles"): continue
    print(f"{who:5s}  {v:17s}  {st.median(xs)/1e6:8.2f}  " + " ".join(f"{x/1e6:.2f}" for x in xs))
for (who, v), xs in sorted(rows.items()):
    if v.endswith("full_tiles"): print(f"{who:5s}  {v}: {xs[0]:.4f}")
def ratio(a, b):
    xs = [x / y for x, y in zip(rows[a], rows[b])]
    return st.median(xs), xs
for a, b in ((("base", "damping-bond"), ("base", "damping")),
             (("new", "damping-bond"), ("new", "damping")),
             (("new", "damping-bond-1h"), ("new", "damping")),
             (("new", "damping"), ("base", "damping")),
             (("new", "damping-bond"), ("base", "damping-bond"))):
    m, xs = ratio(a, b)
    print(f"{a[0]} {a[1]} / {b[0]} {b[1]}: median {m:.3f}  rounds " + " ".join(f"{x:.3f}" for x in xs))
PY
