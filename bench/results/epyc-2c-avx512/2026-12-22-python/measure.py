"""The cost of the Python boundary and the speed-up of simulations in Python
threads (issue 18). Run from the repository's root:
    PYTHONPATH=build/release/python /usr/bin/python3 \
        bench/results/epyc-2c-avx512/2026-12-22-python/measure.py [--quick] [--threads-only]
1. Per step: N calls sim.step(1) from a Python loop against one call
   sim.step(N) (the C++ loop, its GIL released in ~50 ms chunks), and the C++
   program step_loop.cpp (simulation::step(1) N times) when built by
   build_step_loop.sh.
2. Threads: two simulations (threads=1 each) one after the other against
   both at once in two Python threads; their bits compared.
"""
import os
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

import mpsquake

CASES = Path("cases")
HERE = Path(__file__).resolve().parent
quick = "--quick" in sys.argv
threads_only = "--threads-only" in sys.argv
SCENES = [  # name, file, overrides, steps timed
    ("small elastic", "column-1d.toml", {"lattice.D": 4}, 10000),
    ("small failure", "centrifuge-collapse.toml", {"lattice.D": 2.5, "output.snapshot_dt_s": 0}, 20000),
    ("large elastic", "wave-slope.toml", {"lattice.D": 1.6}, 100),
]


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def per_step(file, overrides, n):
    rows = []
    for rep in range(5):
        a = mpsquake.Simulation(CASES / file, threads=1, overrides=overrides)
        b = mpsquake.Simulation(CASES / file, threads=1, overrides=overrides)
        a.step(1), b.step(1)  # the static stage and the first step out of the way

        def loop():
            for _ in range(n):
                a.step(1)

        t_loop = timed(loop)
        t_one = timed(lambda: b.step(n))
        assert a.steps == b.steps == n + 1
        assert a.ux.tobytes() == b.ux.tobytes()
        rows.append((t_loop / n, t_one / n))
    return a.ux.size, min(r[0] for r in rows), min(r[1] for r in rows)


def paired(file, overrides, block=500, rounds=60):
    """Python's cost per step(1) call, paired in time: blocks of `block`
    step(1) calls from a Python loop and one step(block) call, alternated
    (each a few ms, so both see the same load); the median and quartiles of
    the difference per step (us)."""
    a = mpsquake.Simulation(CASES / file, threads=1, overrides=overrides)
    b = mpsquake.Simulation(CASES / file, threads=1, overrides=overrides)
    a.step(1), b.step(1)
    d = []
    for _ in range(rounds):
        def loop():
            for _ in range(block):
                a.step(1)
        t1 = timed(loop)
        t2 = timed(lambda: b.step(block))
        d.append((t1 - t2) / block * 1e6)
    assert a.steps == b.steps and a.ux.tobytes() == b.ux.tobytes()
    q = statistics.quantiles(d, n=4)
    return q[1], q[0], q[2], (t2 / block) * 1e6


def empty_call():
    """The boundary alone: sim.step(0) on a finished run (the call
    dispatched, the argument converted, the busy flag taken; no step, no
    GIL release)."""
    s = mpsquake.Simulation(CASES / "column-1d.toml", threads=1, overrides={"lattice.D": 4, "run.duration_s": 0.1})
    s.run()
    n = 200000
    best0 = float("inf")
    for rep in range(5):
        best0 = min(best0, timed(lambda: [s.step(0) for _ in range(n)]) / n)
    return best0


def cpp_per_step(file, overrides, n):
    """The minimum over 3 repetitions of the C++ loop (step_loop.cpp)."""
    exe = Path("build/release/bench/step_loop_python")
    if not exe.exists():
        return None
    sets = [f"{k}={v}" for k, v in overrides.items()]
    out = subprocess.run([str(exe), str(CASES / file), str(n), *sets], capture_output=True, text=True, check=True)
    return min(float(x) for x in out.stdout.split())


def bits(s):
    return b"".join(s.particles()[k].tobytes() for k in ("ux", "uy", "vx", "vy", "theta"))


def threads_figure():
    """Wall and CPU time (of the whole process) of two runs one after the
    other and at once in two Python threads; CPU / wall of the threaded
    phase is the concurrency reached (2: both ran all the time; 1: the GIL
    or the machine's load serialised them)."""
    o = [{"lattice.D": 2, "run.duration_s": 3.0}, {"lattice.D": 2, "run.duration_s": 3.0,
                                                   "materials[0].damping_percent": 5}]
    rows = []
    for rep in range(1 if quick else 3):
        sims = [mpsquake.Simulation(CASES / "column-1d.toml", threads=1, overrides=x) for x in o]
        c0, t0 = time.process_time(), time.perf_counter()
        for s in sims:
            s.run()
        t_seq, c_seq = time.perf_counter() - t0, time.process_time() - c0
        ref = [bits(s) for s in sims]
        sims = [mpsquake.Simulation(CASES / "column-1d.toml", threads=1, overrides=x) for x in o]
        th = [threading.Thread(target=s.run) for s in sims]
        c0, t0 = time.process_time(), time.perf_counter()
        for t in th:
            t.start()
        for t in th:
            t.join()
        t_par, c_par = time.perf_counter() - t0, time.process_time() - c0
        assert [bits(s) for s in sims] == ref, "threads changed the bits"
        rows.append((t_seq, t_par, c_seq, c_par, os.getloadavg()[0]))
    return sims[0].ux.size, sims[0].steps, rows


if __name__ == "__main__":
    print(f"mpsquake {mpsquake.__version__}, numpy {np.__version__}, {os.cpu_count()} cores, "
          f"load average before {os.getloadavg()[0]:.2f}; minimum over 5 (Python) and 3 (C++) repetitions")
    print("| scene | particles | step(1) from a Python loop (us/step) | one step(N) (us/step) | C++ loop of simulation::step(1) (us/step) | Python overhead per call (us) |")
    print("|---|---|---|---|---|---|")
    for name, f, o, n in ([] if threads_only else SCENES):
        if quick:
            n = max(10, n // 20)
        np_, loop, one = per_step(f, o, n)
        cpp = cpp_per_step(f, o, n)
        cpp_s = f"{cpp * 1e6:.2f}" if cpp else "(not built)"
        print(f"| {name}: {f} {o} | {np_} | {loop * 1e6:.2f} | {one * 1e6:.2f} | {cpp_s} | {(loop - (cpp or one)) * 1e6:.2f} |")
    print("\npaired blocks (500 step(1) calls against one step(500), alternated 60 times): "
          "Python's cost per call, median [quartiles] in us")
    for name, f, o in () if threads_only else (("column D = 4 m", "column-1d.toml", {"lattice.D": 4, "run.duration_s": 300.0}),
                       ("centrifuge D = 2.5 m", "centrifuge-collapse.toml",
                        {"lattice.D": 2.5, "output.snapshot_dt_s": 0})):
        med, q1, q3, step = paired(f, o, rounds=10 if quick else 60)
        print(f"  {name}: {med:+.2f} [{q1:+.2f}, {q3:+.2f}] us per call, against {step:.2f} us per step "
              f"({100 * med / step:.1f} %)")
    print(f"\nan empty call (sim.step(0) on a finished run, a Python list comprehension): {empty_call() * 1e6:.3f} us")
    n, steps, rows = threads_figure()
    print(f"\ntwo simulations of column-1d at D = 2 m ({n} particles, {steps} steps each), threads=1 each:")
    print("| one after the other (s) | two Python threads (s) | speed-up | CPU s sequential | CPU s threaded | concurrency (CPU / wall, threaded) | load average |")
    print("|---|---|---|---|---|---|---|")
    for ts, tp, cs, cp, la in rows:
        print(f"| {ts:.3f} | {tp:.3f} | {ts / tp:.2f} | {cs:.2f} | {cp:.2f} | {cp / tp:.2f} | {la:.2f} |")
    print(f"median speed-up {statistics.median(r[0] / r[1] for r in rows):.2f}; bits equal to each alone")
