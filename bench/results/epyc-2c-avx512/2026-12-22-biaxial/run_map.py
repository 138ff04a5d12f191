#!/usr/bin/python3
"""Biaxial runs of cases/biaxial.toml over micro (c, phi), sigma3 and D; one CSV row per run.

    run_map.py MPSQUAKE OUT.csv WORKDIR [--jobs 2] SPEC...

SPEC is D:c_kPa:phi_deg (each run at sigma3 = 50, 100, 200, 400 kPa). Each run
is `mpsquake run cases/biaxial.toml --threads 1 --no-plots --set ...` into
WORKDIR/<tag> (not kept here); the row holds q_peak, the axial strain at
peak, the initial modulus and the largest kinetic / work ratio (the
program's "biaxial:" line) and the wall time.
"""
import concurrent.futures as cf
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "../../../.."))
SIGMA3 = (50, 100, 200, 400)
LINE = re.compile(r"^biaxial: sigma3 ([\d.e+-]+) kPa, q_peak ([\d.e+-]+) kPa at axial strain ([\d.e+-]+), "
                  r"initial modulus ([\d.e+-]+) MPa, max kinetic / work ([\d.e+-]+)")


def one(exe, work, D, c, phi, s3):
    tag = f"D{D}_c{c}_phi{phi}_s{s3}"
    sets = [f"lattice.D={D}", f"materials.0.cohesion_kPa={c}", f"materials.0.friction_deg={phi}",
            f"biaxial.confining_kPa={s3}", "output.snapshot_dt_s=0"]
    cmd = [exe, "run", os.path.join(ROOT, "cases/biaxial.toml"), "--out", os.path.join(work, tag),
           "--overwrite", "--threads", "1", "--no-plots"]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t0
    m = None
    for ln in p.stdout.splitlines():
        m = LINE.match(ln) or m
    parts = re.search(r"(\d+) particles, dt ([\d.e+-]+) s .*?, (\d+) steps", p.stdout)
    if p.returncode != 0 or not m:
        return f"{D},{c},{phi},{s3},nan,nan,nan,nan,{wall:.1f},0,0,failed: {p.stderr.strip()[-200:]}"
    return (f"{D},{c},{phi},{s3},{m.group(2)},{m.group(3)},{m.group(4)},{m.group(5)},{wall:.1f},"
            f"{parts.group(1)},{parts.group(3)},ok")


def main():
    a = sys.argv[1:]
    jobs = 2
    if "--jobs" in a:
        k = a.index("--jobs")
        jobs = int(a[k + 1])
        del a[k:k + 2]
    exe, out, work = a[:3]
    specs = [tuple(s.split(":")) for s in a[3:]]
    tasks = [(D, c, phi, s3) for (D, c, phi) in specs for s3 in SIGMA3]
    new = not os.path.exists(out)
    with open(out, "a") as f, cf.ThreadPoolExecutor(jobs) as ex:
        if new:
            f.write("D_m,micro_c_kPa,micro_phi_deg,sigma3_kPa,q_peak_kPa,strain_at_peak,initial_modulus_MPa,"
                    "max_kinetic_over_work,wall_s,particles,steps,status\n")
        for row in ex.map(lambda t: one(exe, work, *t), tasks):
            print(row, flush=True)
            f.write(row + "\n")
            f.flush()


if __name__ == "__main__":
    main()
