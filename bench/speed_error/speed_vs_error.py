#!/usr/bin/python3
"""Speed against error: the wave-slope case and the 1-D column over lattice
spacings, precisions and time-step factors.

For every run it records wall time (time stepping only, and setup), the
particle-steps per second, and the error:
  wave-slope  cases/wave-slope-uniform5.toml against the FEM reference
              of the same case (--ref, default
              tests/data/refs/wave-slope-uniform5_fem-h1.csv, the 1 m mesh to
              judge against; the records up to 2026-12-17 used the 2 m mesh,
              tests/data/refs/wave-slope-uniform5_fem-h2.csv): NRMSE at the
              slope top (ax, ay) and the worst receiver;
  column-1d   cases/column-1d.toml against the exact Haskell-Thomson surface
              response of the stated column (161 / 60 / 40 m, Rayleigh
              damping as complex modulus and density): NRMSE of ax and ay.
Writes a CSV table, a Markdown table and a plot (wall time against error).

  /usr/bin/python3 bench/speed_error/speed_vs_error.py --out bench/results/<machine>/<date>-speed-error \
      [--D 4 2 1] [--precision double float] [--dt-factor 0.9 0.45] [--threads 2]
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "bench", "compare"))
from compare_receivers import read_csv  # noqa: E402

G = 9.81
MATS = {  # unit weight kN/m3, G MPa, nu
    "soft": (20, 720, 0.40, 0.07), "ground": (25, 4200, 0.37, 0.03), "rock": (26, 11000, 0.35, 0.03)}


def lame(name):
    gam, g, nu, h = MATS[name]
    rho = gam * 1e3 / G
    mu = g * 1e6
    lam = 2 * mu * nu / (1 - 2 * nu)
    return rho, mu, lam, h


def column_exact(t, p_wave, f1=2.0, f2=8.0, A=1.0, fc=4.0, t0=0.5):
    """Surface acceleration of the stated column for the 2E Ricker input (outcrop
    transfer function, Haskell-Thomson; time factor exp(+i w t))."""
    w1, w2 = 2 * np.pi * f1, 2 * np.pi * f2
    a1, a2 = 2 * w1 * w2 / (w1 + w2), 2 / (w1 + w2)
    dt = t[1] - t[0]
    N = 16384
    tt = np.arange(N) * dt
    s = np.pi * fc * (tt - t0)
    spec = np.fft.rfft(2 * A * (1 - 2 * s * s) * np.exp(-s * s))
    w = 2 * np.pi * np.fft.rfftfreq(N, dt)
    layers = [(161.0, "soft"), (60.0, "ground"), (40.0, "rock")]
    wz = np.where(w == 0, 1e-12, w)
    E = np.ones_like(wz, dtype=complex)
    F = np.ones_like(wz, dtype=complex)
    props = []
    for H, name in layers:
        rho, mu, lam, h = lame(name)
        M = lam + 2 * mu if p_wave else mu
        Ms = M * (1 + 1j * wz * a2 * h)
        rs = rho * (1 - 1j * a1 * h / wz)
        props.append((H, Ms, wz * np.sqrt(rs / Ms)))
    rho, mu, lam, _ = lame("rock")
    Mb = lam + 2 * mu if p_wave else mu
    props.append((0.0, Mb + 0j, wz * np.sqrt(rho / Mb) + 0j))
    for m in range(len(layers)):
        H, Ms, k = props[m]
        _, Mn, kn = props[m + 1]
        am = (k * Ms) / (kn * Mn)
        e, f = np.exp(1j * k * H), np.exp(-1j * k * H)
        E, F = (0.5 * (E * (1 + am) * e + F * (1 - am) * f),
                0.5 * (E * (1 - am) * e + F * (1 + am) * f))
    T = 1.0 / E  # u_surface = 2 E_1 (E_1 = F_1 = 1) over the outcrop motion 2 E_base
    T[w == 0] = 1.0
    # numpy's rfft uses exp(-i w t) forward: component of exp(+i w t) is spec
    out = np.fft.irfft(spec * T, N)
    return np.interp(t, tt, out)


def nrmse(a, b):
    return float(np.sqrt(np.sum((a - b) ** 2) / np.sum(b ** 2)))


def run(exe, scene, outdir, D, prec, dtf, threads):
    # the sweep owns its run folders: a rerun replaces them
    cmd = [exe, "run", scene, "--out", outdir, "--overwrite", "--no-plots", "--quiet", "--threads", str(threads),
           "--set", f"lattice.D={D}", "--set", f'lattice.precision="{prec}"',
           "--set", f"run.dt_factor={dtf}"]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    total = time.time() - t0
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{p.stderr}\n{p.stdout}")
    m = re.search(r"(\d+) particles, dt ([\d.e+-]+) s .*?, (\d+) steps, ([\d.]+) s wall \(setup ([\d.]+) s\), "
                  r"([\d.e+]+) particle-steps/s", p.stdout)
    if not m:
        raise RuntimeError("cannot parse the summary line:\n" + p.stdout)
    return dict(particles=int(m.group(1)), dt=float(m.group(2)), steps=int(m.group(3)),
                wall=float(m.group(4)), setup=float(m.group(5)), rate=float(m.group(6)), total=total)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "release", "sim", "mpsquake"))
    ap.add_argument("--D", nargs="+", type=float, default=[4, 2, 1])
    ap.add_argument("--precision", nargs="+", default=["double", "float"])
    ap.add_argument("--dt-factor", nargs="+", type=float, default=[0.9, 0.45])
    ap.add_argument("--cases", nargs="+", default=["column-1d", "wave-slope"])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--append", action="store_true", help="add to the runs already in OUT/speed_error.json")
    ap.add_argument("--tables-only", action="store_true", help="no runs: tables and plot from OUT/speed_error.json")
    ap.add_argument("--ref", default=os.path.join(ROOT, "tests", "data", "refs", "wave-slope-uniform5_fem-h1.csv"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    if (a.append or a.tables_only) and os.path.exists(os.path.join(a.out, "speed_error.json")):
        with open(os.path.join(a.out, "speed_error.json")) as f:
            rows = json.load(f)
    tr, ref = read_csv(a.ref)
    cases_all = sorted(set(a.cases) | {r["case"] for r in rows}, key=["column-1d", "wave-slope"].index)
    dts_all = sorted(set(a.dt_factor) | {r["dt_factor"] for r in rows}, reverse=True)
    for case in ([] if a.tables_only else a.cases):
        scene = os.path.join(ROOT, "cases", "column-1d.toml" if case == "column-1d" else "wave-slope-uniform5.toml")
        for D in a.D:
            for prec in a.precision:
                for dtf in a.dt_factor:
                    rd = os.path.join(a.out, "runs", f"{case}_D{D:g}_{prec}_dt{dtf:g}")
                    r = run(a.exe, scene, rd, D, prec, dtf, a.threads)
                    t, sim = read_csv(os.path.join(rd, "receivers.csv"))
                    if case == "column-1d":
                        ex = column_exact(t, False)
                        ey = column_exact(t, True)
                        r["err_x"] = nrmse(sim["surface_ax"], ex)
                        r["err_y"] = nrmse(sim["surface_ay"], ey)
                        r["err_worst"] = max(r["err_x"], r["err_y"])
                    else:
                        errs = {}
                        for key in ref:
                            b = ref[key]
                            av = np.interp(tr, t, sim[key])
                            errs[key] = nrmse(av, b)
                        r["err_x"] = errs["slope-top_ax"]
                        r["err_y"] = errs["slope-top_ay"]
                        r["err_worst"] = max(errs.values())
                    r.update(case=case, D=D, precision=prec, dt_factor=dtf)
                    rows.append(r)
                    print(f"{case:10s} D={D:g} {prec:6s} dt_factor={dtf:g}: {r['particles']} particles, "
                          f"{r['steps']} steps, {r['wall']:.2f} s (+{r['setup']:.1f} s setup), "
                          f"{r['rate']:.3g} particle-steps/s, NRMSE x {100*r['err_x']:.2f} % "
                          f"y {100*r['err_y']:.2f} % worst {100*r['err_worst']:.2f} %", flush=True)
                    with open(os.path.join(a.out, "speed_error.json"), "w") as f:
                        json.dump(rows, f, indent=1)
    rows.sort(key=lambda r: (r["case"], r["precision"], r["dt_factor"], -r["D"]))
    keys = ["case", "D", "precision", "dt_factor", "particles", "dt", "steps", "wall", "setup", "rate",
            "err_x", "err_y", "err_worst"]
    with open(os.path.join(a.out, "speed_error.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(a.out, "speed_error.md"), "w") as f:
        f.write("| case | D m | precision | dt factor | particles | steps | wall s | setup s | particle-steps/s "
                "| NRMSE x % | NRMSE y % | worst % |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['case']} | {r['D']:g} | {r['precision']} | {r['dt_factor']:g} | {r['particles']} | "
                    f"{r['steps']} | {r['wall']:.2f} | {r['setup']:.1f} | {r['rate']:.3g} | {100*r['err_x']:.2f} | "
                    f"{100*r['err_y']:.2f} | {100*r['err_worst']:.2f} |\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, len(cases_all), figsize=(6 * len(cases_all), 4.5), squeeze=False)
    for ax, case in zip(axs[0], cases_all):
        for prec, mk in (("double", "o"), ("float", "s")):
            for dtf, col in zip(dts_all, ("C0", "C1", "C2", "C3")):
                sel = [r for r in rows if r["case"] == case and r["precision"] == prec and r["dt_factor"] == dtf]
                if not sel:
                    continue
                ax.loglog([r["wall"] for r in sel], [100 * max(r["err_x"], r["err_y"]) for r in sel],
                          marker=mk, color=col, label=f"{prec}, dt factor {dtf:g}")
                for r in sel:
                    ax.annotate(f"D={r['D']:g}", (r["wall"], 100 * max(r["err_x"], r["err_y"])),
                                fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xlabel("wall time of the time stepping (s), 2 threads")
        ax.set_ylabel("NRMSE (%), worse of ax, ay" + (" at the slope top" if case == "wave-slope" else " at the surface"))
        ax.set_title(case + (f" (5 % damping) vs {os.path.basename(a.ref)}" if case == "wave-slope" else " vs Haskell-Thomson"))
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "speed_error.png"), dpi=120)
    print("wrote", os.path.join(a.out, "speed_error.{csv,md,png,json}"))


if __name__ == "__main__":
    main()
