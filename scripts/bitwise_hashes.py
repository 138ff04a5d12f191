#!/usr/bin/python3
"""Hashes of the shipped cases' results, to prove a refactor changed no bit.

Runs the wave slope at D = 4 m, the centrifuge collapse at D = 2 m and the
1-D column with `mpsquake run`, and hashes, per case, the receivers'
histories (the full doubles of result.h5's /receivers) and, where there is
one, the collapse stage report (every field but the two wall-clock ones,
particle_steps_per_second and contact_share), and the snapshots (every
field of every snapshot: state, pressure, virial stress, broken bonds; as
stored, float32 fields in float32).

  bitwise_hashes.py MPSQUAKE [--record FILE | --check FILE] [--workdir DIR]

--record writes the hashes, --check compares against them (exit 1 on any
difference, naming the case and the part). The baseline lives in
tests/data/bitwise_baseline.txt; it was recorded before the architecture
refactor of issue 13 (commit in its header line).
"""
import argparse
import hashlib
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CASES = [
    ("wave-slope-D4", "cases/wave-slope.toml", ["--set", "lattice.D=4"]),
    ("centrifuge-D2", "cases/centrifuge-collapse.toml", ["--set", "lattice.D=2"]),
    ("column-1d", "cases/column-1d.toml", []),
]
TIMING = {"particle_steps_per_second", "contact_share"}


def digest(arrays):
    h = hashlib.sha256()
    for name, a in arrays:
        h.update(name.encode())
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:32]


def hashes_of(h5path):
    out = {}
    with h5py.File(h5path, "r") as f:
        rec = f["receivers"]
        out["receivers"] = digest([(k, rec[k][()]) for k in ("t", "acceleration", "velocity", "displacement")])
        if "collapse" in f:
            c = f["collapse"]
            parts = [(k, c[k][()]) for k in sorted(c.keys()) if k not in TIMING]
            parts.append(("collapse_stage", np.array(c.attrs["collapse_stage"])))
            out["collapse"] = digest(parts)
        if "snapshots" in f:
            s = f["snapshots"]
            parts = [(f"{k}/{d}", s[k][d][()]) for k in sorted(s.keys()) for d in sorted(s[k].keys())]
            out["snapshots"] = digest(parts)
    return out


def run_all(exe, workdir, threads):
    res = {}
    for name, scene, extra in CASES:
        out = os.path.join(workdir, name)
        cmd = [exe, "run", os.path.join(ROOT, scene), "--out", out, "--threads", str(threads)] + extra
        if os.path.exists(out):
            sys.exit(f"bitwise_hashes: {out} exists: give an empty --workdir")
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"bitwise_hashes: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr[-2000:]}")
        for part, h in hashes_of(os.path.join(out, "result.h5")).items():
            res[f"{name} {part}"] = h
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mpsquake")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--record")
    g.add_argument("--check")
    ap.add_argument("--workdir")
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        got = run_all(a.mpsquake, a.workdir or tmp, a.threads)
    if a.record:
        rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True).stdout.strip()
        with open(a.record, "w") as f:
            f.write(f"# bitwise baseline of the shipped cases, recorded at {rev} (scripts/bitwise_hashes.py)\n")
            for k, v in got.items():
                f.write(f"{k} {v}\n")
        print(f"recorded {len(got)} hashes in {a.record}")
        return 0
    want = {}
    with open(a.check) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            *k, v = line.split()
            want[" ".join(k)] = v
    bad = [k for k in want if got.get(k) != want[k]]
    bad += [k for k in got if k not in want]
    for k in want:
        print(f"{'ok  ' if got.get(k) == want[k] else 'DIFF'} {k} {got.get(k)} (baseline {want[k]})")
    if bad:
        print(f"bitwise_hashes: {len(bad)} of {len(want)} differ: {', '.join(bad)}")
        return 1
    print(f"bitwise_hashes: all {len(want)} hashes equal the baseline")
    return 0


if __name__ == "__main__":
    sys.exit(main())
