#!/usr/bin/python3
"""macro_d.png from macro_scatter.csv (this folder): the mean peak deviator
of five-member ensembles against D at each confining pressure; micro
(100 kPa, 30 deg) filled circles; open squares the tan phi rule (tan phi_micro
scaled by (0.05 / D)^0.114, c unchanged); open triangles the rule from
half.toml (c x 1.194, tan phi x 1.084 per halving), applied at D = 0.025 m.
Error bars: one standard deviation of the five members.

    plot.py [FOLDER]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

d = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
rows = {r["store"]: r for r in csv.DictReader(open(os.path.join(d, "macro_scatter.csv")))}
s3 = [50, 100, 200, 400]
fig, ax = plt.subplots(figsize=(8, 6.5))
for k, s in enumerate(s3):
    col = f"C{k}"
    for prefix, mk, fill, lab in (("D", "o", col, ""), ("rule", "s", "none", ", tan phi rule"),
                                  ("rule2_", "^", "none", ", c and tan phi rule")):
        pts = []
        for name, r in rows.items():
            if name.startswith(prefix) and not name.endswith("m") and name[len(prefix):].replace(".", "").isdigit():
                D = float(name[len(prefix):])
                q = float(r[f"q_mean_{s}kPa"])
                pts.append((D, q, q * float(r[f"q_cv_{s}kPa"])))
        if prefix != "D" and pts:  # a rule is anchored at D = 0.05 m (the micro strength unchanged there)
            r = rows["D0.05"]
            q = float(r[f"q_mean_{s}kPa"])
            pts.append((0.05, q, q * float(r[f"q_cv_{s}kPa"])))
        pts.sort()
        if pts:
            ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], fmt=mk,
                        color=col, mfc=fill, capsize=3, lw=1 if prefix == "D" else 0.8,
                        ls="-" if prefix == "D" else "--", label=f"sigma3 {s} kPa{lab}")
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("D (m)")
ax.set_ylabel("mean q_peak (kPa), 5 members")
ax.set_title("biaxial q_peak against D: fixed micro strength (filled), rules (open)", fontsize=9)
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=7, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.13))
fig.tight_layout()
fig.savefig(os.path.join(d, "macro_d.png"), dpi=110)
print(os.path.join(d, "macro_d.png"))
