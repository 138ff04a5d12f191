#!/usr/bin/python3
"""A/B of two builds, alternated round by round in one sitting.

  bench/ab_rounds.py BASE_BUILD NEW_BUILD [--rounds R] [--out DIR] [--case]

BASE_BUILD and NEW_BUILD are build directories (e.g. build/release of two
checkouts). Each round runs, for A = base and B = new in the order A B in odd
rounds and B A in even ones (so a drift of the shared machine's speed hits
both alike):
  * bench_kernels --benchmark_filter=BM_ElasticStep/double/ (particle-steps/s),
  * bench_failure --benchmark_filter=BM_StepScaling/failing/(5000|80000)/
    (ns per particle-step),
  * with --case: the wave-slope case at D = 2 m, `mpsquake run` (wall s).
Per benchmark it prints the ratio new/base of each round (> 1: new faster for
rates, and for times it prints base/new, so > 1 always means the new build is
faster) and their median, and writes every JSON and a summary to DIR
(default: a fresh folder under /tmp; file the summary under bench/results/).
"""
import argparse
import json
import os
import statistics as st
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run_bench(exe, flt, out):
    cmd = [exe, "--benchmark_filter=" + flt, "--benchmark_repetitions=3", "--benchmark_min_time=0.3",
           "--benchmark_out=" + out, "--benchmark_out_format=json"]
    if os.path.basename(exe) == "bench_kernels":
        cmd.insert(1, "--skip_selfcheck")
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"ab_rounds: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr[-2000:]}")
    d = json.load(open(out))
    res = {}
    for b in d["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        name = b.get("run_name", b["name"])
        if "particle_steps_per_second" in b:
            v = b["particle_steps_per_second"]
        elif "ns_per_particle_step" in b:
            v = 1e9 / b["ns_per_particle_step"]  # as a rate
        else:
            continue
        res[name] = max(res.get(name, 0.0), v)  # best of the repetitions
    return res


def run_case(exe, out):
    t0 = time.monotonic()
    r = subprocess.run([exe, "run", os.path.join(ROOT, "cases", "wave-slope.toml"), "--out", out,
                        "--set", "lattice.D=2", "--threads", "2"], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"ab_rounds: the wave-slope case failed ({r.returncode}):\n{r.stderr[-2000:]}")
    return time.monotonic() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--out")
    ap.add_argument("--case", action="store_true", help="also the wave-slope case at D = 2 m")
    a = ap.parse_args()
    out = a.out or tempfile.mkdtemp(prefix="ab_rounds_")
    os.makedirs(out, exist_ok=True)
    builds = {"base": a.base, "new": a.new}
    for k, b in builds.items():
        for p in ("bench/bench_kernels", "bench/bench_failure", "sim/mpsquake"):
            if not os.access(os.path.join(b, p), os.X_OK):
                sys.exit(f"ab_rounds: {k} build {b}: {p} missing (build the bench_kernels, bench_failure "
                         "and mpsquake targets)")
    rates = {}  # (bench, which) -> [per round]
    for r in range(a.rounds):
        order = ["base", "new"] if r % 2 == 0 else ["new", "base"]
        for which in order:
            b = builds[which]
            got = run_bench(os.path.join(b, "bench/bench_kernels"), "BM_ElasticStep/double/",
                            os.path.join(out, f"kernels_{which}_{r}.json"))
            got.update(run_bench(os.path.join(b, "bench/bench_failure"), "BM_StepScaling/failing/(5000|80000)/",
                                 os.path.join(out, f"failure_{which}_{r}.json")))
            if a.case:
                with tempfile.TemporaryDirectory() as tmp:
                    got["wave-slope D=2 m, whole run (1/s)"] = 1.0 / run_case(os.path.join(b, "sim/mpsquake"),
                                                                              os.path.join(tmp, "ws"))
            for k, v in got.items():
                rates.setdefault(k, {}).setdefault(which, []).append(v)
        print(f"round {r + 1}/{a.rounds} done", file=sys.stderr, flush=True)
    lines = [f"# A/B, {a.rounds} rounds alternated (A B, B A, ...): base {a.base}, new {a.new}",
             "# per benchmark: best-of-3 rate of base and new per round, the ratio new/base per round"
             " (> 1: new faster) and its median",
             f"{'benchmark':48s} {'median':>7s}  ratios per round"]
    for k in sorted(rates):
        b, n = rates[k].get("base", []), rates[k].get("new", [])
        q = [y / x for x, y in zip(b, n)]
        lines.append(f"{k:48s} {st.median(q):7.3f}  " + " ".join(f"{x:.3f}" for x in q))
    text = "\n".join(lines) + "\n"
    open(os.path.join(out, "summary.txt"), "w").write(text)
    print(text, end="")
    print(f"(JSON and summary in {out})", file=sys.stderr)


if __name__ == "__main__":
    main()
