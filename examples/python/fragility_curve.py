#!/usr/bin/python3
"""A fragility curve of the centrifuge slope: the probability that the slope
top is displaced by more than a threshold, against the peak table
acceleration, over a folder of accelerograms scaled to several PGAs.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/fragility_curve.py
    ... fragility_curve.py --folder my_records/ --units g --pga 1 2 3 4 --out fragility.png

Without --folder, a few synthetic accelerograms (band-limited noise, 1-5 Hz,
with a build-up and decay envelope, 10 s, PGA 1 m/s2) are written into a
temporary folder. Every record of the folder (two columns, t and a, or PEER
AT2; `kind = "file"` of docs/scene-files.md) is normalised to its PGA and
scaled to each --pga level, as the table motion of cases/centrifuge-collapse
(its [collapse] stage report needs a stepped sine: here the measure is the
slope-top receiver's permanent horizontal displacement relative to the
table-side receiver at the end, 3 s after the record). The simulations run
in Python threads (threads=1 each, --jobs at once): the module releases the
GIL while stepping. A lognormal curve P = Phi(ln(PGA / theta) / beta) is
fitted by maximum likelihood (scipy.optimize.minimize).

Default size: D = 2 m (430 particles), c = 60 kPa, 4 records x 7 levels =
28 runs of 13 s of simulated time, 2 at once: about 17 s of wall time on 2
cores (theta = 3.46 m/s2, beta = 0.12) (measured
2026-12-22 on the 2-core EPYC VM; docs/python.md). Writes fragility.png
(matplotlib, Agg).
"""
import argparse
import concurrent.futures
import math
import os
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import optimize, signal, stats  # noqa: E402

import mpsquake  # noqa: E402

CASE = Path(__file__).resolve().parents[2] / "cases" / "centrifuge-collapse.toml"


def synthetic_records(folder, n, duration=10.0, dt=0.01, seed=2026):
    """n band-limited noise accelerograms (PGA 1 m/s2) as two-column files."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration + dt / 2, dt)
    env = np.minimum(t / 1.5, 1.0) * np.where(t > 6.0, np.exp(-(t - 6.0) / 1.5), 1.0)
    b, a = signal.butter(4, [1.0, 5.0], btype="band", fs=1.0 / dt)
    paths = []
    for i in range(n):
        acc = signal.filtfilt(b, a, rng.standard_normal(t.size)) * env
        acc[0] = 0.0
        acc /= np.abs(acc).max()
        p = Path(folder) / f"synthetic-{i + 1:02d}.txt"
        with open(p, "w") as f:
            f.write(f"# synthetic accelerogram {i + 1}: band-limited noise 1-5 Hz, PGA 1 m/s2\n")
            f.write("# t (s)  a (m/s2)\n")
            for ti, ai in zip(t, acc):
                f.write(f"{ti:.3f} {ai:.6e}\n")
        paths.append(p)
    return paths


def record_pga_and_length(path, units):
    """The PGA (in the file's units) and the length (s) of a columns file or
    an AT2 file (read here only to normalise; the simulation reads it)."""
    text = Path(path).read_text().splitlines()
    if len(text) > 4 and "NPTS" in text[3].upper():  # PEER AT2: values in g, after 4 header lines
        import re
        npts = int(re.search(r"NPTS\s*=\s*(\d+)", text[3], re.I).group(1))
        dt = float(re.search(r"DT\s*=\s*([0-9.eE+-]+)", text[3], re.I).group(1))
        vals = np.array(" ".join(text[4:]).split(), float)
        return np.abs(vals).max(), npts * dt
    rows = np.array([ln.split()[:2] for ln in text if ln.strip() and not ln.lstrip().startswith("#")], float)
    return np.abs(rows[:, 1]).max(), rows[-1, 0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--folder", help="a folder of accelerograms (*.txt, *.csv, *.dat, *.at2); default: synthetic")
    ap.add_argument("--records", type=int, default=4, help="synthetic records written without --folder (default 4)")
    ap.add_argument("--units", default="m/s2", help="units of the folder's columns files (m/s2, g, gal)")
    ap.add_argument("--pga", type=float, nargs="+", default=[2, 2.5, 3, 3.5, 4, 5, 6], help="m/s2 levels")
    ap.add_argument("--D", type=float, default=2.0, help="particle spacing, m (default 2: 430 particles)")
    ap.add_argument("--cohesion", type=float, default=60.0, help="kPa (default 60)")
    ap.add_argument("--threshold", type=float, default=0.3, help="m of permanent displacement (default 0.3)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count(), help="simulations at once (Python threads)")
    ap.add_argument("--out", default="fragility.png")
    a = ap.parse_args()

    tmp = None
    if a.folder:
        records = sorted(p for p in Path(a.folder).iterdir()
                         if p.suffix.lower() in (".txt", ".csv", ".dat", ".at2"))
        units = a.units
    else:
        tmp = tempfile.TemporaryDirectory(prefix="mpsquake-records-")
        records = synthetic_records(tmp.name, a.records)
        units = "m/s2"
    if not records:
        print(f"no accelerograms in {a.folder}", file=sys.stderr)
        return 1
    to_ms2 = {"m/s2": 1.0, "g": 9.81, "gal": 0.01, "cm/s2": 0.01}[units]

    base = tomllib.loads(CASE.read_text())
    base.pop("collapse", None)  # the stage report is for a stepped sine
    base.setdefault("output", {})["snapshot_dt_s"] = 0.0
    base["lattice"]["D"] = a.D
    base["materials"][0]["cohesion_kPa"] = a.cohesion

    def run(rec, pga):
        peak, length = record_pga_and_length(rec, units)
        at2 = rec.suffix.lower() == ".at2"
        sc = dict(base)
        sc["container"] = {"enabled": True, "table_x": {
            "kind": "file", "path": str(rec), "units": "g" if at2 else units,
            "scale": pga / (peak * (9.81 if at2 else to_ms2))}}
        sc["run"] = dict(base["run"], duration_s=round(length + 3.0, 2))
        sim = mpsquake.Simulation(mpsquake.scene_from_dict(sc, source=f"<{rec.name} at {pga} m/s2>"), threads=1)
        sim.run()
        r = sim.receivers()
        top, side = r["names"].index("slope-top"), r["names"].index("table-side")
        u = r["disp"][-1, top, 0] - r["disp"][-1, side, 0]
        return rec.name, pga, float(u), sim.unstable

    print(f"{len(records)} records x {len(a.pga)} PGA levels, D = {a.D} m, c = {a.cohesion} kPa, "
          f"{a.jobs} at once", flush=True)
    t0 = time.perf_counter()
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futs = [pool.submit(run, rec, pga) for rec in records for pga in a.pga]
        for f in concurrent.futures.as_completed(futs):
            name, pga, u, unstable = f.result()
            results.append((name, pga, u))
            print(f"  {name} at {pga:g} m/s2: u = {u:+.3f} m{'  UNSTABLE ' + unstable if unstable else ''}",
                  flush=True)
    wall = time.perf_counter() - t0

    levels = np.array(sorted(a.pga))
    n = np.array([sum(1 for r in results if r[1] == p) for p in levels])
    k = np.array([sum(1 for r in results if r[1] == p and abs(r[2]) > a.threshold) for p in levels])

    def nll(x):
        theta, beta = math.exp(x[0]), math.exp(x[1])
        p = np.clip(stats.norm.cdf(np.log(levels / theta) / beta), 1e-9, 1 - 1e-9)
        return -np.sum(k * np.log(p) + (n - k) * np.log(1 - p))

    if k.sum() == 0 or (k == n).all():
        print(f"every run {'failed' if k.sum() else 'held'}: no curve to fit; change --pga or --cohesion",
              file=sys.stderr)
        return 1
    x0 = [math.log(np.median(levels)), math.log(0.5)]
    fit = optimize.minimize(nll, x0, method="Nelder-Mead")
    theta, beta = math.exp(fit.x[0]), math.exp(fit.x[1])
    print(f"fragility: theta = {theta:.2f} m/s2 (median PGA of failure), beta = {beta:.2f}; "
          f"{len(results)} runs in {wall:.0f} s")

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for rec in records:
        pts = sorted((r[1], abs(r[2])) for r in results if r[0] == rec.name)
        ax1.plot([p for p, _ in pts], [max(u, 1e-4) for _, u in pts], "o-", label=rec.name)
    ax1.axhline(a.threshold, color="k", ls="--", lw=1, label="threshold")
    ax1.set_yscale("log")
    ax1.set_xlabel("PGA of the table (m/s2)")
    ax1.set_ylabel("permanent slope-top displacement (m)")
    ax1.legend(fontsize=7)
    pg = np.linspace(0.01, levels.max() * 1.2, 200)
    ax2.plot(levels, k / n, "o", label="share of records over the threshold")
    ax2.plot(pg, stats.norm.cdf(np.log(pg / theta) / beta), "-",
             label=f"lognormal fit: theta = {theta:.2f} m/s2, beta = {beta:.2f}")
    ax2.set_ylim(-0.05, 1.05)
    ax2.set_xlabel("PGA of the table (m/s2)")
    ax2.set_ylabel(f"P(displacement > {a.threshold} m)")
    ax2.legend(fontsize=8, loc="lower right")
    fig.suptitle(f"centrifuge slope, D = {a.D} m, c = {a.cohesion} kPa: fragility over {len(records)} records")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")
    if tmp:
        tmp.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(main())
