#!/usr/bin/python3
"""The campaign store at scale (issue 16, docs/campaigns.md "At 1,000 cores"):
the schema of a real store (made by `mpsquake campaign` on a one-sample
campaign of the centrifuge case, 2 parameters, 2 metrics), filled with
100,000 rows of the same shape the way the writer writes them: WAL journal,
synchronous=NORMAL, one transaction per row (mark running, then record).
Prints the writer's transactions per second and the store's size per 1e5
samples.

    bench/campaign/store_scale.py [--rows N]
"""
import argparse
import os
import random
import sqlite3
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = os.path.join(ROOT, "build", "release", "sim", "mpsquake")
CAMPAIGN = f"""[campaign]
scene = "{ROOT}/cases/centrifuge-collapse.toml"
set = ["lattice.D=2", "run.duration_s=1", "output.snapshot_dt_s=0"]
design = "lhs"
samples = 1
[[parameters]]
key = "materials.soil.cohesion_kPa"
name = "cohesion_kPa"
min = 20
max = 400
[[parameters]]
key = "materials.soil.friction_deg"
name = "friction_deg"
min = 25
max = 40
[[metrics]]
name = "collapse_stage"
kind = "collapse_stage"
[[metrics]]
name = "collapse_time_s"
kind = "collapse_time"
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rows", type=int, default=100_000)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        f = os.path.join(tmp, "c.toml")
        open(f, "w").write(CAMPAIGN)
        subprocess.run([EXE, "campaign", f, "--out", os.path.join(tmp, "real"), "--quiet"], check=True,
                       stdout=subprocess.DEVNULL)
        real = sqlite3.connect(os.path.join(tmp, "real", "campaign.sqlite"))
        schema = [r[0] for r in real.execute("SELECT sql FROM sqlite_master WHERE type = 'table'")]
        row = real.execute("SELECT * FROM samples").fetchone()
        cols = [r[1] for r in real.execute("PRAGMA table_info(samples)")]
        real.close()
        path = os.path.join(tmp, "big.sqlite")
        db = sqlite3.connect(path, isolation_level=None)
        db.execute("PRAGMA journal_mode=WAL")
        db.execute("PRAGMA synchronous=NORMAL")
        for s in schema:
            db.execute(s)
        q = f"INSERT OR REPLACE INTO samples ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})"
        rnd = random.Random(1)
        t = time.perf_counter()
        for i in range(a.rows):
            r = list(row)
            r[cols.index("hash")] = f"{rnd.getrandbits(128):032x}"
            r[cols.index("idx")] = i
            for status in ("running", "done"):  # the writer's two transactions per sample
                r[cols.index("status")] = status
                db.execute("BEGIN IMMEDIATE")
                db.execute(q, r)
                db.execute("COMMIT")
        wall = time.perf_counter() - t
        db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
        db.close()
        size = os.path.getsize(path)
        print(f"{a.rows} samples, 2 transactions each: {2 * a.rows / wall:.0f} transactions/s, "
              f"{a.rows / wall:.0f} samples/s for one writer; store {size / 1e6:.1f} MB "
              f"({size / a.rows:.0f} bytes per sample, {size / a.rows * 1e5 / 1e6:.1f} MB per 1e5 samples)")


if __name__ == "__main__":
    sys.exit(main())
