#!/usr/bin/python3
"""Compare two receiver CSVs of the wave-slope layout (B is the reference).

Layout (as tests/data/refs/wave-slope-uniform5_fem-h1.csv): '#' comment
lines, a header `t,<receiver>_ax,<receiver>_ay,...`, then one row per time.
B is interpolated linearly onto A's times within the span both cover. Per
receiver and component:
    NRMSE      = ||a - b||_2 / ||b||_2
    peak ratio = max|a| / max|b|
    lag        = the shift s (in A's time step) maximising sum a(t) b(t - s),
                 only printed, to tell a phase error from an amplitude error.

Usage:
  compare_receivers.py A.csv B.csv [--labels A B] [--components slope-top_ax ...]
      [--plot out.png] [--plot-all] [--json out.json] [--t-max T]
      [--max-nrmse X [--receiver slope-top] [--component ax]] [--bound NAME=X ...]
--max-nrmse makes the exit status 1 when the NRMSE of the selected receiver
(all receivers if --receiver is not given) and component(s) exceeds X, or is
not finite; --bound NAME=X (repeatable) does the same for one receiver
(NAME = plain) or one column (NAME = plain_ax). Otherwise the exit status is 0.
"""

import argparse
import re
import json
import math
import sys

import numpy as np


def read_csv(path):
    with open(path) as f:
        lines = [ln for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    # a unit in brackets after a name ("t [s]", "toe_ax [m/s2]") is not part of it
    header = [re.sub(r"\s*\[[^\]]*\]\s*$", "", h.strip()) for h in lines[0].split(",")]
    if header[0] != "t":
        sys.exit(f"compare: {path}: first column must be t, got {header[0]!r}")
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    if data.ndim != 2 or data.shape[1] != len(header):
        sys.exit(f"compare: {path}: rows do not match the header")
    return data[:, 0], {h: data[:, k] for k, h in enumerate(header) if k > 0}


def metrics(a, b, dt):
    nb = float(np.linalg.norm(b))
    nrmse = float(np.linalg.norm(a - b)) / nb if nb > 0 else math.inf
    pb = float(np.max(np.abs(b)))
    peak = float(np.max(np.abs(a))) / pb if pb > 0 else math.inf
    if not (np.any(a) and np.any(b)):
        return nrmse, peak, math.nan
    xc = np.correlate(a, b, mode="full")
    lag = (int(np.argmax(xc)) - (len(b) - 1)) * dt
    return nrmse, peak, lag


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b", help="the reference")
    ap.add_argument("--labels", nargs=2, default=None, metavar=("A", "B"))
    ap.add_argument("--components", nargs="+", default=None,
                    help="columns to compare, e.g. slope-top_ax plain_ay (default: all common)")
    ap.add_argument("--t-max", type=float, default=None, help="compare on t <= T only")
    ap.add_argument("--plot", default=None, help="PNG of slope-top a against b")
    ap.add_argument("--plot-all", action="store_true", help="plot every receiver, not only slope-top")
    ap.add_argument("--json", default=None, help="write the table as JSON")
    ap.add_argument("--max-nrmse", type=float, default=None)
    ap.add_argument("--receiver", default=None, help="receiver the --max-nrmse bound applies to")
    ap.add_argument("--component", choices=("ax", "ay"), default=None,
                    help="component the --max-nrmse bound applies to (default both)")
    ap.add_argument("--bound", action="append", default=[], metavar="NAME=X",
                    help="NRMSE bound for a receiver (plain=0.1) or a column (plain_ax=0.1)")
    args = ap.parse_args()
    la, lb = args.labels or (args.a, args.b)

    ta, ca = read_csv(args.a)
    tb, cb = read_csv(args.b)
    t0, t1 = max(ta[0], tb[0]), min(ta[-1], tb[-1])
    if args.t_max is not None:
        t1 = min(t1, args.t_max)
    sel = (ta >= t0 - 1e-9) & (ta <= t1 + 1e-9)
    if sel.sum() < 2:
        sys.exit("compare: the two files share no time span")
    t = ta[sel]
    dt = float(np.median(np.diff(t)))
    cols = args.components or [c for c in ca if c in cb]
    missing = [c for c in cols if c not in ca or c not in cb]
    if missing:
        sys.exit(f"compare: columns missing in one file: {missing}")

    rows = []
    for c in cols:
        a = ca[c][sel]
        b = np.interp(t, tb, cb[c])
        rec, comp = c.rsplit("_", 1)
        nrmse, peak, lag = metrics(a, b, dt)
        rows.append(dict(receiver=rec, component=comp, nrmse=nrmse, peak_ratio=peak, lag_s=lag,
                         peak_a=float(np.max(np.abs(a))), peak_b=float(np.max(np.abs(b)))))

    print(f"A = {la}\nB = {lb} (reference)\ncommon span [{t0:g}, {t1:g}] s, {len(t)} samples")
    print(f"{'receiver':<10} {'comp':<4} {'NRMSE %':>8} {'peak A/B':>9} {'max|A|':>10} {'max|B|':>10} {'lag ms':>7}")
    for r in rows:
        print(f"{r['receiver']:<10} {r['component']:<4} {100 * r['nrmse']:8.2f} {r['peak_ratio']:9.4f} "
              f"{r['peak_a']:10.4e} {r['peak_b']:10.4e} {1000 * r['lag_s']:7.1f}")

    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(a=la, b=lb, span=[t0, t1], samples=int(len(t)), rows=rows), f, indent=1)

    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        recs = [r for r in dict.fromkeys(x["receiver"] for x in rows)]
        if not args.plot_all:
            recs = [r for r in recs if r == "slope-top"] or recs[:1]
        fig, axes = plt.subplots(len(recs), 2, figsize=(11, 2.6 * len(recs) + 0.6), squeeze=False,
                                 sharex=True)
        bykey = {(r["receiver"], r["component"]): r for r in rows}
        for i, rec in enumerate(recs):
            for j, comp in enumerate(("ax", "ay")):
                ax = axes[i][j]
                key = f"{rec}_{comp}"
                if (rec, comp) not in bykey:
                    ax.set_visible(False)
                    continue
                ax.plot(tb, cb[key], "k-", lw=1.2, label=lb)
                ax.plot(t, ca[key][sel], "r--", lw=1.0, label=la)
                r = bykey[(rec, comp)]
                ax.set_title(f"{rec} {comp}: NRMSE {100 * r['nrmse']:.1f} %, peak ratio {r['peak_ratio']:.3f}",
                             fontsize=9)
                ax.set_xlim(t0, t1)
                ax.set_ylabel("m/s$^2$")
                ax.grid(alpha=0.3)
        axes[0][0].legend(fontsize=8, loc="upper left")
        for ax in axes[-1]:
            ax.set_xlabel("t (s)")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"plot: {args.plot}")

    bounds = []  # (receiver or None, component or None, bound)
    if args.max_nrmse is not None:
        bounds.append((args.receiver, args.component, args.max_nrmse))
    for b in args.bound:
        name, _, x = b.partition("=")
        rec, comp = (name.rsplit("_", 1) if name.endswith(("_ax", "_ay")) else (name, None))
        bounds.append((rec, comp, float(x)))
    failed = False
    for rec, comp, x in bounds:
        checked = [r for r in rows
                   if (rec is None or r["receiver"] == rec) and (comp is None or r["component"] == comp)]
        if not checked:
            print(f"FAIL: no column matches receiver {rec} component {comp}")
            failed = True
            continue
        for r in checked:
            ok = r["nrmse"] <= x  # False for NaN
            failed |= not ok
            print(f"{'PASS' if ok else 'FAIL'}: {r['receiver']}_{r['component']} NRMSE "
                  f"{100 * r['nrmse']:.2f} % {'<=' if ok else '>'} {100 * x:.2f} %")
    if failed:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
