#!/usr/bin/python3
"""The scatter and the D-dependence of the biaxial macro strength.

Reads campaign stores whose samples are a grid of micro cohesion (an
ensemble: values within a percent of each other) x confining pressure
(`biaxial_peak` metric named q_peak_kPa), fits the Mohr-Coulomb envelope of
each ensemble member (fit as mpsquake::fit_mohr_coulomb: t = a + b s), and
prints, per store, the mean and standard deviation of c' and phi' over the
members, the envelope of the members' median q, and the scatter of q at each
confining pressure.

    macro_scatter.py LABEL=DIR/campaign.sqlite [LABEL=...] [--csv OUT.csv]
"""
import math
import sqlite3
import statistics as st
import sys


def fit(s3, q):
    s = [a + b / 2 for a, b in zip(s3, q)]
    t = [b / 2 for b in q]
    n = len(s)
    ms, mt = sum(s) / n, sum(t) / n
    b = sum((x - ms) * (y - mt) for x, y in zip(s, t)) / sum((x - ms) ** 2 for x in s)
    a = mt - b * ms
    phi = math.asin(b)
    return a / math.cos(phi), math.degrees(phi)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    out = sys.argv[sys.argv.index("--csv") + 1] if "--csv" in sys.argv else None
    if "--csv" in sys.argv:
        args.remove(out)
    if not args:
        sys.exit(__doc__)
    rows = []
    print(f"{'store':>10} {'members':>7} {'c_mean':>8} {'c_sd':>6} {'phi_mean':>8} {'phi_sd':>6} "
          f"{'c_med_env':>9} {'phi_med_env':>11}  q sd/mean at each sigma3")
    for spec in args:
        label, path = spec.split("=", 1)
        db = sqlite3.connect(path)
        data = {}
        for c, s3, q, status in db.execute("SELECT cohesion_kPa, confining_kPa, q_peak_kPa, status FROM samples"):
            if status == "done":
                data.setdefault(c, {})[s3] = q
        sig = sorted({s for d in data.values() for s in d})
        members = [c for c in sorted(data) if len(data[c]) == len(sig)]
        fits = [fit(sig, [data[c][s] for s in sig]) for c in members]
        cs, ps = [f[0] for f in fits], [f[1] for f in fits]
        med = [st.median(data[c][s] for c in members) for s in sig]
        cm, pm = fit(sig, med)
        qsd = [st.stdev([data[c][s] for c in members]) / st.mean([data[c][s] for c in members]) for s in sig]
        print(f"{label:>10} {len(members):>7} {st.mean(cs):8.1f} {st.stdev(cs):6.1f} {st.mean(ps):8.2f} "
              f"{st.stdev(ps):6.2f} {cm:9.1f} {pm:11.2f}  " + " ".join(f"{100 * x:.1f}%" for x in qsd))
        rows.append((label, len(members), st.mean(cs), st.stdev(cs), st.mean(ps), st.stdev(ps), cm, pm,
                     *[st.mean(data[c][s] for c in members) for s in sig], *qsd))
    if out:
        with open(out, "w") as f:
            f.write("store,members,c_mean_kPa,c_sd_kPa,phi_mean_deg,phi_sd_deg,c_median_envelope_kPa,"
                    "phi_median_envelope_deg," + ",".join(f"q_mean_{s:g}kPa" for s in sig) + "," +
                    ",".join(f"q_cv_{s:g}kPa" for s in sig) + "\n")
            for r in rows:
                f.write(",".join(str(x) if isinstance(x, (str, int)) else f"{x:.6g}" for x in r) + "\n")


if __name__ == "__main__":
    main()
