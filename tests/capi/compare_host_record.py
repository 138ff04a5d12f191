#!/usr/bin/python3
"""Compares a host's surface record (examples/c_host.c, fortran_host.f90:
t ax ay vx vy dx dy, 17 significant digits, so each value is read back as
the very double the host had) with receiver 0 of `mpsquake run`'s
result.h5 (/receivers/t, acceleration, velocity, displacement: full
doubles). Exit 0 only when every value is bitwise equal.
  compare_host_record.py HOST.txt RESULT.h5"""
import sys

import h5py
import numpy as np

host = np.loadtxt(sys.argv[1], comments="#", ndmin=2)
with h5py.File(sys.argv[2], "r") as f:
    g = f["receivers"]
    ref = np.column_stack([g["t"][:]] + [g[k][:, 0, c] for k in ("acceleration", "velocity", "displacement")
                                          for c in (0, 1)])
if host.shape != ref.shape:
    print(f"FAIL: host record {host.shape} (samples, columns), mpsquake run's {ref.shape}")
    sys.exit(1)
diff = np.abs(host - ref)
names = ["t", "ax", "ay", "vx", "vy", "dx", "dy"]
peak = np.abs(ref[:, 1]).max()
if not np.array_equal(host, ref):
    worst = np.unravel_index(np.argmax(diff), diff.shape)
    print(f"FAIL: not bitwise equal: {int((host != ref).sum())} values differ; the largest "
          f"|diff| {diff.max():.3g} in {names[worst[1]]} at sample {worst[0]}")
    sys.exit(1)
if not peak > 0.1:
    print(f"FAIL: the surface acceleration peaks at {peak:.3g} m/s2: the input did not arrive")
    sys.exit(1)
print(f"ok: {host.shape[0]} samples x 7 columns bitwise equal to mpsquake run's result.h5 "
      f"(surface peak ax {peak:.4g} m/s2)")
