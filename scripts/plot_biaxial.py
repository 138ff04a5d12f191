#!/usr/bin/python3
"""Draw a biaxial test (a scene with [biaxial]) as PNG.

    scripts/plot_biaxial.py RESULT_DIR [--out DIR]

biaxial.png, from RESULT_DIR/biaxial.csv (written by the run):
  left    the deviator q = sigma1 - sigma3 (kPa) and the volumetric strain
          (compression positive, %, from the start of the axial stage) against the axial strain (%), the peak
          marked;
  right   the kinetic energy as a fraction of the external work done on the
          specimen (log scale): the test is quasi-static while it stays small.
biaxial_band.png, from RESULT_DIR/result.h5 (its last snapshot), and
biaxial_band_peak.png (the snapshot nearest the peak of q): the particles at
their deformed positions (grey) and the broken bonds drawn as red lines
between their two particles: the shear band.
Needs the Debian numpy, matplotlib and h5py (/usr/bin/python3).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402


def fail(msg):
    print(f"plot_biaxial.py: {msg}", file=sys.stderr)
    sys.exit(1)


def curves(csv, png):
    d = np.genfromtxt(csv, delimiter=",", names=True)
    if d.size < 2:
        fail(f"{csv}: expected at least two rows")
    ea = 100 * d["axial_strain"]
    axial = d["axial_strain"] > 0
    q = d["q_Pa"] / 1e3
    fig, (a1, a3) = plt.subplots(1, 2, figsize=(11, 4.2))
    a1.plot(ea[axial], q[axial], "k-", label="q = sigma1 - sigma3")
    k = int(np.argmax(np.where(axial, q, -np.inf)))
    a1.plot([ea[k]], [q[k]], "ro")
    a1.annotate(f" q_peak = {q[k]:.4g} kPa", (ea[k], q[k]))
    a1.set_xlabel("axial strain (%)")
    a1.set_ylabel("deviator q (kPa)")
    a2 = a1.twinx()
    a2.plot(ea[axial], 100 * d["volumetric_strain_shear"][axial], "b--", label="volumetric strain")
    a2.set_ylabel("volumetric strain, compression + (%)", color="b")
    s3 = d["sigma3_Pa"][-1] / 1e3
    a1.set_title(f"biaxial test, sigma3 = {s3:.4g} kPa")
    r = d["kinetic_over_work"]
    ok = r > 0
    a3.semilogy(d["t_s"][ok], r[ok], "k-")
    a3.set_xlabel("time (s)")
    a3.set_ylabel("kinetic energy / external work")
    a3.set_title("quasi-static check")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return float(d["t_s"][k])


def band(h5, png, t_want=None):
    """The broken bonds of the snapshot nearest t_want (None: the last)."""
    import h5py

    with h5py.File(h5, "r") as f:
        x0 = np.asarray(f["particles/x0"][()])
        y0 = np.asarray(f["particles/y0"][()])
        snaps = f["snapshots"] if "snapshots" in f else None
        count = int(snaps.attrs.get("count", len(snaps))) if snaps is not None else 0
        names = sorted(snaps.keys())[:count] if count else []
        if not names:
            print(f"plot_biaxial.py: {h5}: no snapshot, no band picture", file=sys.stderr)
            return
        times = [float(snaps[n]["t"][()]) for n in names]
        k = len(names) - 1 if t_want is None else int(np.argmin(np.abs(np.asarray(times) - t_want)))
        g = snaps[names[k]]
        x = x0 + np.asarray(g["ux"][()])
        y = y0 + np.asarray(g["uy"][()])
        t = times[k]
        b = np.asarray(g["broken"][()]).reshape(-1, 2) if "broken" in g else np.zeros((0, 2), int)
    fig, ax = plt.subplots(figsize=(4.5, 8))
    ax.scatter(x, y, s=4, c="0.7", linewidths=0)
    if len(b):
        seg = np.stack([np.stack([x[b[:, 0]], y[b[:, 0]]], 1), np.stack([x[b[:, 1]], y[b[:, 1]]], 1)], 1)
        ax.add_collection(LineCollection(seg, colors="#d62728", linewidths=1.0))
    ax.set_aspect("equal")
    what = "last snapshot" if t_want is None else f"snapshot nearest the peak (t = {t_want:.3g} s)"
    ax.set_title(f"broken bonds: {len(b)}, t = {t:.3g} s\n{what}", fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dir")
    p.add_argument("--out", default=None)
    a = p.parse_args()
    out = a.out or a.dir
    csv = os.path.join(a.dir, "biaxial.csv")
    if not os.path.exists(csv):
        fail(f"{csv}: not found (is it a biaxial run?)")
    t_peak = curves(csv, os.path.join(out, "biaxial.png"))
    h5 = os.path.join(a.dir, "result.h5")
    if os.path.exists(h5):
        band(h5, os.path.join(out, "biaxial_band.png"))
        band(h5, os.path.join(out, "biaxial_band_peak.png"), t_peak)


if __name__ == "__main__":
    main()
