#!/usr/bin/python3
"""Calibrate the soil's cohesion of the centrifuge case so that the slope
collapses in the 600 gal stage (stage 6), with scipy.optimize.brentq.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/calibrate_cohesion.py
    ... calibrate_cohesion.py --D 1.0 --stage 6 --out cohesion.png

cases/centrifuge-collapse.toml shakes a 25 m slope in stages of 100..700 gal;
the collapse stage is the first whose end finds the slope top displaced by
more than `collapse.threshold_m` (1 m) relative to the table. The collapse
stage grows with the cohesion c (see the caveat below), so the cohesion at
which the slope just survives stage `--stage` is the root of

    f(log10 c) = log10(max(u, 1 mm) / threshold) + (stage - k)

where u is the slope top's permanent displacement at the end of stage k:
k = --stage, or an earlier stage in which the slope collapsed (the run is
then stopped there, and f > 0 grows by one per stage earlier). f jumps
where the slope gives way; brentq brackets the jump to --xtol in log10 c.
With --method optuna, optuna's TPE sampler minimises f^2 instead. Each
evaluation is one Simulation, stepped stage by stage (run_until each
stage's end).

A caveat, measured: at the default D = 2 m the collapse stage is not
monotone in c. Sixteen cohesions from 100 to 800 kPa (geometric) gave the
collapse stages 2 4 3 4 4 5 5 - 5 - 7 - - 6 - - (-: none by 49 s): with 430
particles the collapse hangs on which few bonds break first. brentq then
finds one transition from "collapsed by stage 6" to "not", not the only
one (the default run: 366.7 kPa collapses in stage 6, 374.7 kPa does not).
At D = 1 m (1,518 particles) six cohesions 50, 100, 200, 300, 400, 600 kPa
gave 3 3 4 4 6 - : monotone, and 400 kPa in stage 6 as the case's notes say.
Read the default's answer as a scale of c, and calibrate at --D 1 (8 to 10
runs of 40 to 80 s each on the loaded 2-core VM: 6 to 12 minutes).

Default size: D = 2 m (430 particles), 6 to 10 runs of at most 42 s of
simulated time: about 12 s of wall time (optuna, 16 trials: 24 s), measured
2026-12-22 on the 2-core EPYC VM (docs/python.md). At the case's D = 0.5 m
the answer is different again (the micro strength depends on D) and each
run takes ~10 minutes. Writes cohesion.png (matplotlib, Agg): the slope
top's displacement at each stage end for every cohesion tried, and f
against c.
"""
import argparse
import math
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

import mpsquake  # noqa: E402

CASE = Path(__file__).resolve().parents[2] / "cases" / "centrifuge-collapse.toml"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", default=str(CASE), help="the centrifuge scene (default: %(default)s)")
    ap.add_argument("--D", type=float, default=2.0, help="particle spacing, m (default 2: 430 particles)")
    ap.add_argument("--stage", type=int, default=6, help="the stage the slope is to collapse in (default 6: 600 gal)")
    ap.add_argument("--c-min", type=float, default=20.0, help="kPa, lower end of the bracket")
    ap.add_argument("--c-max", type=float, default=2000.0, help="kPa, upper end of the bracket")
    ap.add_argument("--xtol", type=float, default=0.01, help="tolerance in log10 c (0.01: 2.3 %%)")
    ap.add_argument("--method", choices=("brentq", "optuna"), default="brentq",
                    help="scipy's brentq (default) or optuna's TPE sampler on f(log10 c)^2")
    ap.add_argument("--trials", type=int, default=16, help="optuna trials (default 16)")
    ap.add_argument("--threads", type=int, default=0, help="threads of each simulation (0: all cores)")
    ap.add_argument("--out", default="cohesion.png", help="the plot (default %(default)s)")
    a = ap.parse_args()

    base = mpsquake.load_scene(a.scene)
    tried = {}  # c -> (stage ends, displacements, collapse stage)

    def displacement(c):
        """The slope top's displacement at the end of stage `a.stage` (or of
        an earlier collapse stage) at cohesion c (kPa); each c run once."""
        if c in tried:
            return tried[c][1][-1]
        sim = mpsquake.Simulation(a.scene, threads=a.threads, overrides={
            "lattice.D": a.D, "materials[0].cohesion_kPa": c, "output.snapshot_dt_s": 0})
        t0 = time.perf_counter()
        for k, t_end in enumerate(base.stage_end_s[:a.stage], start=1):
            sim.run_until(t_end)
            while len(sim.stages()) < k and sim.step(1):  # the stage is reported at its end step
                pass
            if sim.result()["collapse_stage"] or sim.over:
                break
        st = sim.stages()
        u = [s["slope_top_ux"] for s in st]
        cs = sim.result()["collapse_stage"]
        tried[c] = ([s["stage"] for s in st], u, cs)
        print(f"  c = {c:8.2f} kPa: collapse stage {cs or 'none'} ({len(st)} stages run), "
              f"u = {u[-1]:+.3f} m at the end of stage {st[-1]['stage']}  "
              f"[{time.perf_counter() - t0:.1f} s, {sim.ux.size} particles]", flush=True)
        return u[-1]

    threshold = 1.0
    print(f"{base.name}: D = {a.D} m, collapse in stage {a.stage} wanted "
          f"(threshold {threshold} m); brentq on log10 c in [{a.c_min}, {a.c_max}] kPa", flush=True)

    def f(logc):
        c = 10.0 ** logc
        u = displacement(c)
        stage = tried[c][0][-1]  # the last stage run: the collapse stage if it came earlier
        return math.log10(max(u, 1e-3) / threshold) + (a.stage - stage)

    t0 = time.perf_counter()
    lo, hi = math.log10(a.c_min), math.log10(a.c_max)
    flo, fhi = f(lo), f(hi)
    if flo <= 0 or fhi >= 0:
        print(f"no sign change of f in the bracket (f = {flo:+.2f} at c_min, {fhi:+.2f} at c_max): "
              f"widen --c-min/--c-max", file=sys.stderr)
        return 1
    if a.method == "brentq":
        root = brentq(f, lo, hi, xtol=a.xtol)
    else:
        import optuna
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        study = optuna.create_study(sampler=optuna.samplers.TPESampler(seed=1))
        study.enqueue_trial({"log10_c": lo})
        study.enqueue_trial({"log10_c": hi})
        study.optimize(lambda tr: f(tr.suggest_float("log10_c", lo, hi)) ** 2, n_trials=a.trials)
        root = study.best_params["log10_c"]
    c_star = 10.0 ** root
    wall = time.perf_counter() - t0
    # the nearest cohesions tried on either side of the root
    below = [c for c, v in tried.items() if v[2] and v[2] <= a.stage]
    above = [c for c, v in tried.items() if not v[2] or v[2] > a.stage]
    how = f"brentq, xtol {a.xtol} in log10 c" if a.method == "brentq" else f"optuna TPE, {a.trials} trials"
    print(f"c = {c_star:.1f} kPa ({how}): collapse by stage {a.stage} "
          f"at {max(below):.1f} kPa, none by it at {min(above):.1f} kPa; {len(tried)} runs in {wall:.0f} s")

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    cmap = plt.get_cmap("viridis")
    cs = sorted(tried)
    for i, c in enumerate(cs):
        stages, u, _ = tried[c]
        ax1.plot(stages, [max(abs(x), 1e-4) for x in u], "o-", color=cmap(i / max(1, len(cs) - 1)),
                 label=f"{c:.0f} kPa")
    ax1.axhline(threshold, color="k", ls="--", lw=1, label="threshold")
    ax1.set_yscale("log")
    ax1.set_xlabel("stage (amplitude = 100 x stage gal)")
    ax1.set_ylabel("|slope-top displacement| at the stage end (m)")
    ax1.legend(fontsize=7, ncol=2)
    ax2.plot(cs, [f(math.log10(c)) for c in cs], "o")
    ax2.axvline(c_star, color="r", lw=1, label=f"c = {c_star:.1f} kPa")
    ax2.axhline(0, color="k", lw=0.5)
    ax2.set_xscale("log")
    ax2.set_xlabel("cohesion c (kPa)")
    ax2.set_ylabel(f"f = log10(u / threshold) + ({a.stage} - stage)")
    ax2.legend()
    fig.suptitle(f"{base.name}, D = {a.D} m: cohesion for a collapse in stage {a.stage} ({a.method})")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
