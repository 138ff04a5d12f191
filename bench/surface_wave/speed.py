#!/usr/bin/python3
"""Rayleigh pulse speed from mpsquake_surface_wave output.

  /usr/bin/python3 bench/surface_wave/speed.py FILE.csv [FILE.csv ...]

For every file: the arrival-time difference of the surface-normal
displacement pulse between the receivers at 200 and 400 m (and 100 and 300 m),
from the peak of the cross-correlation of the two traces in a window around
the Rayleigh arrival, interpolated to 1/64 of the time step (band-limited
interpolation, zero-padded spectrum); the speed is the difference of the
receivers' positions along the surface over that time, against the exact
Rayleigh speed of the material (root of the Rayleigh equation).
"""
import re
import sys

import numpy as np


def rayleigh_speed(vs, vp):
    k2 = (vs / vp) ** 2
    f = lambda x: (2 - x) ** 2 - 4 * np.sqrt(1 - x) * np.sqrt(1 - k2 * x)  # x = (c/vs)^2
    lo, hi = 0.5, 0.99999
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return vs * np.sqrt(0.5 * (lo + hi))


def read(path):
    head, pos = {}, {}
    with open(path) as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            if "surface_wave" in line:
                head = dict(kv.split("=") for kv in line.split()[2:])
            m = re.match(r"# receiver (\S+) m: particle at s = (\S+) m", line)
            if m:
                pos[float(m.group(1))] = float(m.group(2))
    with open(path) as fh:
        lines = [l for l in fh if not l.startswith("#")]
    names = lines[0].strip().split(",")
    vals = np.loadtxt(lines[1:], delimiter=",")
    data = {n: vals[:, k] for k, n in enumerate(names)}
    return head, pos, data


def window(t, x, t0, t1):
    """x on [t0, t1] with cosine tapers over the first and last fifth (Tukey)."""
    w = np.zeros_like(x)
    m = (t >= t0) & (t <= t1)
    n = int(m.sum())
    k = max(n // 5, 1)
    tap = np.ones(n)
    ramp = 0.5 * (1 - np.cos(np.pi * np.arange(k) / k))
    tap[:k] = ramp
    tap[n - k:] = ramp[::-1]
    w[m] = x[m] * tap
    return w


def lag(t, a, b, up=64):
    dt = t[1] - t[0]
    n = 1
    while n < 2 * len(a):
        n *= 2
    A = np.fft.rfft(a, n)
    B = np.fft.rfft(b, n)
    c = np.fft.irfft(np.conj(A) * B, n * up)  # band-limited, up-sampled cross-correlation
    k = int(np.argmax(c))
    if k > n * up // 2:
        k -= n * up
    return k * dt / up


def main():
    print("file                         D    angle   pair      c_meas m/s   c_R m/s   error %")
    for path in sys.argv[1:]:
        head, pos, d = read(path)
        vs, vp = float(head["vs"]), float(head["vp"])
        cr = rayleigh_speed(vs, vp)
        t = d["t"]
        for a, b in ((200.0, 400.0), (100.0, 300.0)):
            sa, sb = pos[a], pos[b]
            xa = window(t, d["n%g" % a], sa / cr - 0.08, sa / cr + 0.12)
            xb = window(t, d["n%g" % b], sb / cr - 0.08, sb / cr + 0.12)
            L = lag(t, xa, xb)
            c = (sb - sa) / L
            print("%-26s %4s %6s   %3g-%3g   %10.3f  %9.3f  %+8.3f" % (
                path.split("/")[-1], head["D"], head["angle"], a, b, c, cr, 100 * (c / cr - 1)))


if __name__ == "__main__":
    main()
