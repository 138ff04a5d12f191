#!/usr/bin/python3
"""Plot bench/results/dispersion.csv (written by mpsquake_dispersion).

    /usr/bin/python3 bench/dispersion/plot_dispersion.py [CSV] [PNG]

Top row: phase-speed error (%) against particles per wavelength (log x), P and
S waves, one line per (re/D, Poisson ratio). Bottom row: |error| on log-log
axes with a slope -2 guide (second-order convergence of the lattice).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
results = os.path.join(here, "..", "results")
src = sys.argv[1] if len(sys.argv) > 1 else os.path.join(results, "dispersion.csv")
dst = sys.argv[2] if len(sys.argv) > 2 else os.path.join(results, "dispersion.png")

series = {}
with open(src, newline="") as f:
    for row in csv.DictReader(f):
        key = (row["kind"], float(row["re_over_D"]), float(row["poisson"]))
        series.setdefault(key, []).append((int(row["ppw"]), 100.0 * float(row["rel_error"])))

fig, axes = plt.subplots(2, 2, figsize=(11, 8.5), sharex=True)
colours = {0.25: "tab:blue", 0.40: "tab:orange", 0.49: "tab:green"}
styles = {2.1: ("-", "o"), 3.1: ("--", "s")}
for col, kind in enumerate(("P", "S")):
    top, bottom = axes[0][col], axes[1][col]
    for (k, re, nu), pts in sorted(series.items()):
        if k != kind:
            continue
        pts.sort()
        x = [p for p, _ in pts]
        y = [e for _, e in pts]
        ls, mk = styles.get(re, ("-.", "^"))
        lab = f"re = {re:g} D, nu = {nu:.2f}"
        top.plot(x, y, ls, marker=mk, ms=4, color=colours.get(nu, "k"), label=lab)
        bottom.plot(x, [abs(e) for e in y], ls, marker=mk, ms=4, color=colours.get(nu, "k"), label=lab)
    top.axhspan(-1, 1, color="0.9", zorder=0)
    top.axvline(40, color="0.5", lw=0.8, ls=":")
    top.axhline(0, color="k", lw=0.6)
    top.set_xscale("log")
    top.set_ylabel("speed error (%)")
    top.set_title(f"{kind} wave: (measured - theory) / theory")
    top.grid(True, which="both", alpha=0.3)
    # slope -2 guide through 1 % at 10 ppw
    gx = [5, 80]
    bottom.plot(gx, [1.0 * (10 / g) ** 2 for g in gx], color="0.4", lw=1, ls=":", label="slope -2")
    bottom.axvline(40, color="0.5", lw=0.8, ls=":")
    bottom.set_xscale("log")
    bottom.set_yscale("log")
    bottom.set_xlabel("particles per wavelength")
    bottom.set_ylabel("|speed error| (%)")
    bottom.grid(True, which="both", alpha=0.3)
    ticks = [5, 6, 8, 10, 15, 20, 30, 40, 60, 80]
    bottom.set_xticks(ticks)
    bottom.set_xticklabels([str(t) for t in ticks])
axes[0][0].legend(fontsize=8, loc="lower right")
fig.suptitle("MPS lattice dispersion, standing plane waves (periodic box, leapfrog at 0.5 dt_limit)")
fig.tight_layout()
os.makedirs(os.path.dirname(os.path.abspath(dst)), exist_ok=True)
fig.savefig(dst, dpi=130)
print(f"wrote {os.path.normpath(dst)}")
