#!/usr/bin/python3
"""Reads an mpsquake result.h5 with h5py (test helper of tests/sim/test_output.cpp).

    check_h5py.py DIR SAMPLES SNAPSHOTS PARTICLES [--killed]

Checks that the file opens as is (no h5clear), the layout of
docs/result-files.md, and the counts: exact, or at least SAMPLES samples and
SNAPSHOTS snapshots with --killed (a run stopped by SIGKILL). Exit status 1
and a message on the first failure.
"""
import math
import os
import sys

import h5py
import numpy as np


def fail(msg):
    print(f"check_h5py: {msg}", file=sys.stderr)
    sys.exit(1)


def main():
    d, samples, snapshots, particles = sys.argv[1], *map(int, sys.argv[2:5])
    killed = "--killed" in sys.argv[5:]
    # a run that did not finish keeps the .part name (docs/result-files.md)
    with h5py.File(os.path.join(d, "result.h5.part" if killed else "result.h5"), "r") as f:
        names = [n.decode() if isinstance(n, bytes) else n for n in f["receivers/names"][()]]
        nr = len(names)
        t = f["receivers/t"][()]
        acc = f["receivers/acceleration"][()]
        if (len(t) < samples) if killed else (len(t) != samples):
            fail(f"{len(t)} samples, expected {'at least ' if killed else ''}{samples}")
        if acc.shape[1:] != (nr, 2) or acc.shape[0] < len(t) or acc.dtype != np.float64:
            fail(f"acceleration {acc.shape} {acc.dtype}")
        if np.isnan(acc[: len(t)]).any():
            fail("NaN (unwritten) samples among the first len(t)")
        if not isinstance(f.attrs["scene_text"], str) or not f.attrs["scene_text"].startswith("name"):
            fail("scene_text attribute")
        completed = int(f.attrs["completed"])
        if completed != (0 if killed else 1):
            fail(f"completed = {completed}")
        count = int(f["snapshots"].attrs["count"])
        if (count < snapshots) if killed else (count != snapshots):
            fail(f"{count} snapshots, expected {snapshots}")
        for k in range(count):
            g = f[f"snapshots/{k:06d}"]
            for name in ("ux", "uy", "vx", "vy", "theta", "p", "sxx", "syy", "sxy"):
                if g[name].shape != (particles,) or g[name].dtype != np.float32:
                    fail(f"snapshot {k}: {name} {g[name].shape} {g[name].dtype}")
            xyz = g["xyz"][()]
            if xyz.shape != (particles, 3) or not (xyz[:, 2] == 0).all():
                fail(f"snapshot {k}: xyz")
            if not math.isfinite(float(g["t"][()])):
                fail(f"snapshot {k}: t")
        for name in ("id", "x0", "y0", "material", "vertex"):
            if f["particles"][name].shape != (particles,):
                fail(f"particles/{name}")


if __name__ == "__main__":
    main()
