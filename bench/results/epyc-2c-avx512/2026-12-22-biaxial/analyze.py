#!/usr/bin/python3
"""The Mohr-Coulomb envelopes of runs.csv (run_map.py): macro c', phi' per
(D, micro c, micro phi), the fit residual; map.png (macro against micro).

    analyze.py [runs.csv] [--png map.png]

The fit is t = a + b s over the four sigma3 (s = sigma3 + q/2, t = q/2),
sin(phi') = b, c' = a / cos(phi'): the same least squares as
mpsquake::fit_mohr_coulomb (sim/biaxial.cpp).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fit(s3, q):
    s = [a + b / 2 for a, b in zip(s3, q)]
    t = [b / 2 for b in q]
    n = len(s)
    ms, mt = sum(s) / n, sum(t) / n
    b = sum((x - ms) * (y - mt) for x, y in zip(s, t)) / sum((x - ms) ** 2 for x in s)
    a = mt - b * ms
    phi = math.asin(b)
    res = math.sqrt(sum((y - a - b * x) ** 2 for x, y in zip(s, t)) / n)
    return a / math.cos(phi), math.degrees(phi), res


def main():
    args = sys.argv[1:]
    here = os.path.dirname(os.path.abspath(__file__))
    png = os.path.join(here, "map.png")
    if "--png" in args:
        k = args.index("--png")
        png = args[k + 1]
        del args[k:k + 2]
    path = args[0] if args else os.path.join(here, "runs.csv")
    groups = {}
    for r in csv.DictReader(open(path)):
        if r["status"] != "ok" and not r["status"].startswith("unstable"):
            continue
        key = (float(r["D_m"]), float(r["micro_c_kPa"]), float(r["micro_phi_deg"]))
        groups.setdefault(key, []).append(r)
    print("| D m | micro c kPa | micro phi deg | q_peak kPa at sigma3 = 50/100/200/400 | macro c' kPa | "
          "macro phi' deg | residual kPa | max KE/work | wall s per run |")
    print("|---|---|---|---|---|---|---|---|---|")
    out = []
    for key in sorted(groups):
        rs = sorted(groups[key], key=lambda r: float(r["sigma3_kPa"]))
        if len(rs) < 2:
            continue
        s3 = [float(r["sigma3_kPa"]) for r in rs]
        q = [float(r["q_peak_kPa"]) for r in rs]
        c, phi, res = fit(s3, q)
        ke = max((float(r["max_kinetic_over_work"]) for r in rs if r["status"] == "ok"), default=float("nan"))
        walls = "/".join(f"{float(r['wall_s']):.0f}" for r in rs)
        print(f"| {key[0]:g} | {key[1]:g} | {key[2]:g} | {' / '.join(f'{x:.0f}' for x in q)} | {c:.0f} | "
              f"{phi:.2f} | {res:.1f} | {ke:.3g} | {walls} |")
        out.append((key, c, phi, res))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for (D, mc, mphi), c, phi, _ in out:
        mk = "o" if D >= 0.05 else "s"
        col = {20.0: "tab:blue", 30.0: "tab:orange", 40.0: "tab:green"}.get(mphi, "k")
        a1.plot([mc], [c], mk, color=col, mfc="none" if D < 0.05 else col)
        a2.plot([mphi], [phi], mk, color=col, mfc="none" if D < 0.05 else col)
    a1.set_xlabel("micro c (kPa)")
    a1.set_ylabel("macro c' (kPa)")
    a2.set_xlabel("micro phi (deg)")
    a2.set_ylabel("macro phi' (deg)")
    a1.set_title("filled: D = 0.05 m (40 x 80); open: D = 0.025 m")
    a2.set_title("colour: micro phi 20 / 30 / 40 deg")
    fig.tight_layout()
    fig.savefig(png, dpi=100)


if __name__ == "__main__":
    main()
