#!/usr/bin/python3
"""Sub-sample time shift between two receiver histories.

For every receiver component common to A and B: the NRMSE of A against B,
and the shift s (A(t) replaced by A(t + s), linear interpolation, searched on
[-5, 5] ms in 0.25 ms steps) that minimises it, with the NRMSE after the
shift. s > 0: A arrives late by s. Separates a phase (arrival time) error from an
amplitude or shape error, at a resolution finer than the 5 ms sampling.

  /usr/bin/python3 bench/compare/shift_fit.py A/receivers.csv B.csv [--components slope-top_ax ...]
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_receivers import read_csv  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b", help="the reference")
    ap.add_argument("--components", nargs="+", default=None)
    args = ap.parse_args()
    ta, A = read_csv(args.a)
    tb, B = read_csv(args.b)
    comps = args.components or [c for c in A if c in B]
    t = tb[(tb >= max(ta[0], tb[0]) - 1e-12) & (tb <= min(ta[-1], tb[-1]) + 1e-12)]
    shifts = np.arange(-20, 21) * 0.25e-3
    print(f"{'component':<16} {'NRMSE %':>8} {'shift ms':>9} {'shifted %':>10}")
    for c in comps:
        a = np.interp(t, ta, A[c])
        b = np.interp(t, tb, B[c])
        nb = np.linalg.norm(b)
        errs = [np.linalg.norm(np.interp(t + s, ta, A[c]) - b) / nb for s in shifts]
        k = int(np.argmin(errs))
        print(f"{c:<16} {100 * np.linalg.norm(a - b) / nb:8.2f} {1e3 * shifts[k]:+9.2f} {100 * errs[k]:10.2f}")


if __name__ == "__main__":
    main()
