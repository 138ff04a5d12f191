#!/usr/bin/python3
"""The search of a calibration (mpsquake calibrate FILE --out DIR):
DIR/calibration.png from DIR/calibration.csv and DIR/answer.toml. One
unknown: the metric (the collapse stage) of every evaluation against the
unknown, coarse and fine stages apart, the interval that meets the target
shaded, the answer marked; below, the evaluations in the order asked.
Several unknowns: the misfit against the evaluation number, and each
unknown's path.

    plot_calibration.py DIR
"""
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    rows = list(csv.DictReader(open(os.path.join(d, "calibration.csv"))))
    ans = open(os.path.join(d, "answer.toml")).read()
    if not rows:
        sys.exit("plot_calibration: no evaluations")
    cols = list(rows[0].keys())
    if "macro_cohesion_kPa" in cols:  # a macro-strength target: the misfit, then the fitted c', phi'
        metric = "misfit"
        unknowns = cols[2:cols.index(metric)]
    else:
        unknowns = cols[2:cols.index("status") - 1]
        metric = cols[cols.index("status") - 1]
    fig, axes = plt.subplots(2, 1, figsize=(7, 6.5), height_ratios=[3, 2])
    ax = axes[0]
    if len(unknowns) == 1:
        u = unknowns[0]
        collapse = metric == "collapse_stage"
        top = max([float(r[metric]) for r in rows if r[metric] != "nan"] + [0]) + 1
        # a slope that stood (stage 0) is the strongest: drawn above every stage
        yv = lambda r: top if collapse and float(r[metric]) == 0 else float(r[metric])
        for stage, mk, col in (("coarse", "s", "tab:gray"), ("fine", "o", "tab:blue")):
            pts = [(float(r[u]), yv(r)) for r in rows if r["stage"] == stage and r[metric] != "nan"]
            if pts:
                ax.plot(*zip(*pts), mk, color=col, ms=6, label=f"{stage} ({len(pts)})", alpha=0.8)
        m = re.search(r"lower = \[([^,]+), ([^\]]+)\]\s*upper = \[([^,]+), ([^\]]+)\]", ans)
        if m:
            lo_lo, lo_hi, up_lo, up_hi = map(float, m.groups())
            ax.axvspan(lo_hi, up_lo, color="tab:green", alpha=0.15, label="meets the target")
            for a, b in ((lo_lo, lo_hi), (up_lo, up_hi)):
                ax.axvspan(a, b, color="tab:orange", alpha=0.15)
        a = re.search(r'^"[^"]+" = ([^ ]+)', ans, re.M)
        if a and a.group(1) != "nan":
            ax.axvline(float(a.group(1)), color="tab:green", lw=1.5, label=f"answer {float(a.group(1)):.4g}")
        if metric == "misfit":  # each point's fitted envelope beside it
            for r in rows:
                if r[metric] != "nan":
                    ax.annotate(f"{float(r['macro_cohesion_kPa']):.0f} kPa, {float(r['macro_friction_deg']):.1f}\u00b0",
                                (float(r[u]), float(r[metric])), fontsize=6, xytext=(3, 3),
                                textcoords="offset points", color="0.35")
            t = re.search(r"target_cohesion_kPa = ([^\s]+)\s*target_friction_deg = ([^\s]+)", ans)
            if t:
                ax.set_title(f"target c' = {float(t.group(1)):.4g} kPa, phi' = {float(t.group(2)):.4g} deg "
                             "(labels: each point's fitted c', phi')", fontsize=8)
        xs = [float(r[u]) for r in rows]
        if min(xs) > 0 and max(xs) / min(xs) > 5:
            ax.set_xscale("log")
        ax.set_xlabel(u)
        ax.set_ylabel(metric)
        if collapse:
            ticks = list(range(1, int(top)))
            ax.set_yticks(ticks + [top], [str(t) for t in ticks] + ["stood"])
        ax.legend(fontsize=8)
        axes[1].plot(range(1, len(rows) + 1), xs, "o-", ms=4)
        axes[1].set_ylabel(u)
        if min(xs) > 0 and max(xs) / min(xs) > 5:
            axes[1].set_yscale("log")
    else:
        ys = [float(r[metric]) for r in rows]
        ax.plot(range(1, len(rows) + 1), ys, "o-", ms=4)
        ax.set_ylabel(metric)
        for u in unknowns:
            axes[1].plot(range(1, len(rows) + 1), [float(r[u]) for r in rows], "o-", ms=3, label=u)
        axes[1].legend(fontsize=8)
    axes[1].set_xlabel("evaluation (in the order the search asked)")
    head = ans.splitlines()[1].lstrip("# ") if len(ans.splitlines()) > 1 else ""
    fig.suptitle(f"calibration: {head[:90]}", fontsize=9)
    for a in axes:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "calibration.png"), dpi=110)
    print(f"plot_calibration: {os.path.join(d, 'calibration.png')}")


if __name__ == "__main__":
    main()
