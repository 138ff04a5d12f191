#!/usr/bin/python3
"""Plot the receiver accelerations of an `mpsquake run` (DIR/receivers.csv).

    scripts/plot_receivers.py DIR [--ref REF.csv [--ref-label LABEL]]
                              [--label LABEL] [--out PNG]

One row of axes per receiver, horizontal (ax) and vertical (ay) side by
side. --ref overlays a reference CSV of the same column layout
(t,<name>_ax,<name>_ay,...; '#' lines are comments), e.g.
tests/data/refs/wave-slope-uniform5_fem-h1.csv, the FEM reference of
cases/wave-slope-uniform5.toml (compare a run of that case with it, not one
of the layered cases/wave-slope.toml); receivers are matched by
name, and for each matched component the NRMSE of the run against the
reference, ||a - a_ref||_2 / ||a_ref||_2 over the reference samples inside
the run's time span (the run linearly interpolated onto them), is shown in
the legend and printed. DIR may also be the CSV file itself. A run stopped
part way plots what it wrote. Needs the Debian numpy and matplotlib
(/usr/bin/python3); draws with the Agg backend, no display needed.
"""
import argparse
import re
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_receivers_csv(path):
    """Returns (t, {name: (ax, ay)}, [names in file order])."""
    with open(path, encoding="utf-8") as f:
        lines = [ln.strip() for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        sys.exit(f"{path}: no header line")
    # a unit in brackets after a name ("t [s]", "toe_ax [m/s2]") is not part of it
    header = [re.sub(r"\s*\[[^\]]*\]\s*$", "", h.strip()) for h in lines[0].split(",")]
    if header[0] != "t" or len(header) % 2 != 1:
        sys.exit(f"{path}: expected a header t,<name>_ax,<name>_ay,...; got {lines[0]!r}")
    rows = []
    for k, ln in enumerate(lines[1:], start=2):
        fields = ln.split(",")
        if len(fields) != len(header):  # e.g. the last line of an interrupted write
            print(f"{path}: line {k}: {len(fields)} fields, expected {len(header)}; skipped",
                  file=sys.stderr)
            continue
        rows.append([float(v) for v in fields])
    data = np.array(rows, dtype=float).reshape(-1, len(header))
    names, series = [], {}
    for j in range(1, len(header), 2):
        hx, hy = header[j], header[j + 1]
        if not (hx.endswith("_ax") and hy.endswith("_ay") and hx[:-3] == hy[:-3]):
            sys.exit(f"{path}: columns {j + 1}, {j + 2}: expected <name>_ax,<name>_ay; "
                     f"got {hx},{hy}")
        names.append(hx[:-3])
        series[hx[:-3]] = (data[:, j], data[:, j + 1])
    return data[:, 0], series, names


def nrmse(t, a, t_ref, a_ref):
    """NRMSE of a (at t) against a_ref (at t_ref) over t_ref inside [t0, t1]."""
    if len(t) < 2:
        return None
    inside = (t_ref >= t[0]) & (t_ref <= t[-1])
    if not inside.any():
        return None
    ref = a_ref[inside]
    norm = np.linalg.norm(ref)
    if norm == 0:
        return None
    return float(np.linalg.norm(np.interp(t_ref[inside], t, a) - ref) / norm)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", help="the output directory of mpsquake run (or its receivers.csv)")
    ap.add_argument("--ref", help="reference CSV of the same column layout")
    ap.add_argument("--ref-label", help="legend label of the reference (default: its file name)")
    ap.add_argument("--label", help="legend label of the run (default: the directory name)")
    ap.add_argument("--out", help="PNG to write (default: DIR/receivers.png)")
    args = ap.parse_args()

    csv = args.dir if os.path.isfile(args.dir) else os.path.join(args.dir, "receivers.csv")
    if not os.path.isfile(csv):
        sys.exit(f"{csv}: no such file")
    run_dir = os.path.dirname(os.path.abspath(csv))
    label = args.label or os.path.basename(run_dir)
    if csv.endswith(".part") and not args.out:
        # a run that did not complete (docs/result-files.md): no receivers.png
        # beside its files, where it would look like a complete run's plot
        sys.exit(f"{csv}: the run did not complete; give --out PNG outside its directory")
    out = args.out or os.path.join(run_dir, "receivers.png")

    t, series, names = read_receivers_csv(csv)
    if not names:
        sys.exit(f"{csv}: no receivers")
    ref = None
    if args.ref:
        ref = read_receivers_csv(args.ref)
        ref_label = args.ref_label or os.path.splitext(os.path.basename(args.ref))[0]
        missing = [n for n in names if n not in ref[1]]
        if missing:
            print(f"{args.ref}: no columns for {', '.join(missing)}", file=sys.stderr)

    fig, axes = plt.subplots(len(names), 2, figsize=(11, 1.0 + 2.0 * len(names)), sharex=True,
                             squeeze=False)
    for r, name in enumerate(names):
        for c, comp in enumerate(("ax", "ay")):
            ax = axes[r][c]
            run_label = label
            if ref is not None and name in ref[1]:
                e = nrmse(t, series[name][c], ref[0], ref[1][name][c])
                ax.plot(ref[0], ref[1][name][c], color="0.55", lw=1.6, label=ref_label)
                if e is not None:
                    run_label = f"{label} (NRMSE {100 * e:.1f} %)"
                    print(f"{name}_{comp}: NRMSE {e:.4f}")
            ax.plot(t, series[name][c], color="C0", lw=0.9, label=run_label)
            ax.set_title(f"{name}: {comp}", fontsize=9, loc="left")
            ax.set_ylabel("m/s2", fontsize=8)
            ax.tick_params(labelsize=8)
            ax.grid(True, lw=0.3)
            ax.legend(fontsize=7, loc="upper right")
    for c in range(2):
        axes[-1][c].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
