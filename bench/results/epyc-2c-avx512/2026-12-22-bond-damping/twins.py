#!/usr/bin/python3
"""Damped scenes with rayleigh.form = "bond" (and "particle") run by several
builds, instruction sets and thread counts; prints the hashes of result.h5
(scripts/bitwise_hashes.py hashes_of): every line of a scene must agree.

  twins.py RELEASE_MPSQUAKE NOSIMD_MPSQUAKE
"""
import os
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "../../../.."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from bitwise_hashes import hashes_of  # noqa: E402

SCENES = [("column-1d", "cases/column-1d.toml", []),
          ("wave-slope-D4", "cases/wave-slope.toml", ["--set", "lattice.D=4", "--set", "run.duration_s=3"])]


def main():
    release, nosimd = sys.argv[1], sys.argv[2]
    runs = [("release best isa, 2 threads", release, {}, 2),
            ("release best isa, 1 thread", release, {}, 1),
            ("release MPSQUAKE_ISA=scalar, 2 threads", release, {"MPSQUAKE_ISA": "scalar"}, 2),
            ("release MPSQUAKE_ISA=avx2, 2 threads", release, {"MPSQUAKE_ISA": "avx2"}, 2),
            ("no-simd build, 2 threads", nosimd, {}, 2)]
    bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        for form in ("bond", "particle"):
            for name, scene, extra in SCENES:
                seen = set()
                for k, (what, exe, env, th) in enumerate(runs):
                    out = os.path.join(tmp, f"{form}-{name}-{k}")
                    cmd = [exe, "run", os.path.join(ROOT, scene), "--out", out, "--threads", str(th),
                           "--set", f'rayleigh.form="{form}"'] + extra
                    r = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, **env})
                    if r.returncode != 0:
                        sys.exit(f"{' '.join(cmd)} failed:\n{r.stderr[-2000:]}")
                    h = hashes_of(os.path.join(out, "result.h5"))
                    key = " ".join(f"{p}={v}" for p, v in sorted(h.items()))
                    seen.add(key)
                    print(f"{form:8s} {name:14s} {what:40s} {key}")
                bad += len(seen) != 1
    print("all equal" if bad == 0 else f"{bad} scene(s) differ")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
