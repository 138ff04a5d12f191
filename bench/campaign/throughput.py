#!/usr/bin/python3
"""Campaign throughput on this machine (issue 16): for each campaign, the same
samples three ways, in one sitting:

  campaign   `mpsquake campaign FILE --out DIR` (early stop off, so every
             sample runs as far as `mpsquake run` does), all cores;
  one by one `mpsquake run` of each sample, --threads = cores, --no-plots;
  ideal      the sum of each sample's single-thread `mpsquake run` wall
             time divided by the cores.

Then the same campaign with early stop on (particle-steps saved), and a
checkpoint of the largest sample (write time and size).

    bench/campaign/throughput.py [--samples N] [--out RESULTS_DIR] [--identity]

Defaults: 64 samples of cases/campaigns/centrifuge-cohesion.toml (D = 2 m)
and of cases/campaigns/wave-slope-stiffness.toml (D = 8 m); the figures go
to stdout and, with --out, to RESULTS_DIR/throughput.json.
"""
import argparse
import json
import os
import re
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = os.path.join(ROOT, "build", "release", "sim", "mpsquake")


def sh(cmd):
    t = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode not in (0,):
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr[-2000:]}")
    return time.perf_counter() - t, p.stdout


def campaign_copy(src, tmp, samples, early_stop):
    text = open(src).read()
    text = re.sub(r"^scene = \"\.\./", f'scene = "{ROOT}/cases/', text, flags=re.M)
    text = re.sub(r"^samples = \d+", f"samples = {samples}", text, flags=re.M)
    text = text.replace("[campaign]\n", f"[campaign]\nearly_stop = {'true' if early_stop else 'false'}\n", 1)
    name = os.path.join(tmp, ("es-" if early_stop else "") + os.path.basename(src))
    open(name, "w").write(text)
    return name


def store_sum(dbfile, col):
    db = sqlite3.connect(dbfile)
    return db.execute(f"SELECT sum({col}), count(*) FROM samples WHERE status = 'done'").fetchone()


def measure(src, samples, cores, tmp):
    f = campaign_copy(src, tmp, samples, early_stop=False)
    _, listing = sh([EXE, "campaign", f, "--out", os.path.join(tmp, "list"), "--list"])
    sets = []
    for line in listing.splitlines()[1:]:
        sets.append(re.findall(r"--set '([^']*)'", line))
    scene = re.search(r'^scene = "([^"]*)"', open(f).read(), re.M).group(1)
    out = os.path.join(tmp, "c-" + os.path.basename(src))
    wall_c, _ = sh([EXE, "campaign", f, "--out", out, "--quiet", "--threads", str(cores)])
    psteps, n = store_sum(os.path.join(out, "campaign.sqlite"), "particle_steps")
    one_by_one = ideal1 = 0.0
    for k, s in enumerate(sets):
        args = [a for x in s for a in ("--set", x)]
        r = os.path.join(tmp, "r")
        w, _ = sh([EXE, "run", scene, "--out", r, "--overwrite", "--no-plots", "--quiet", "--threads", str(cores)] + args)
        one_by_one += w
        w1, _ = sh([EXE, "run", scene, "--out", r, "--overwrite", "--no-plots", "--quiet", "--threads", "1"] + args)
        ideal1 += w1
    fe = campaign_copy(src, tmp, samples, early_stop=True)
    oute = os.path.join(tmp, "e-" + os.path.basename(src))
    wall_e, _ = sh([EXE, "campaign", fe, "--out", oute, "--quiet", "--threads", str(cores)])
    psteps_e, _ = store_sum(os.path.join(oute, "campaign.sqlite"), "particle_steps")
    return {
        "campaign": os.path.relpath(src, ROOT), "samples": n, "cores": cores,
        "particle_steps": psteps,
        "campaign_wall_s": wall_c, "one_by_one_wall_s": one_by_one, "ideal_wall_s": ideal1 / cores,
        "campaign_samples_per_hour": 3600 * n / wall_c, "one_by_one_samples_per_hour": 3600 * n / one_by_one,
        "ideal_samples_per_hour": 3600 * n / (ideal1 / cores),
        "campaign_particle_steps_per_s": psteps / wall_c, "one_by_one_particle_steps_per_s": psteps / one_by_one,
        "speedup_vs_one_by_one": one_by_one / wall_c, "efficiency_vs_ideal": (ideal1 / cores) / wall_c,
        "early_stop_wall_s": wall_e, "early_stop_particle_steps": psteps_e,
        "early_stop_saved_particle_steps_share": 1 - psteps_e / psteps if psteps else 0,
    }


def rows(db):
    return subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tests", "cli", "campaign_rows.py"), db],
                          stdout=subprocess.PIPE, text=True, check=True).stdout


def identity(src, samples, cores, tmp):
    """The same campaign on 1 process, on 3 MPI ranks, and killed (SIGKILL) at a
    random moment and resumed: the stores' rows compared."""
    import random
    f = campaign_copy(src, tmp, samples, early_stop=True)
    out = {}
    one = os.path.join(tmp, "id-one")
    w1, _ = sh([EXE, "campaign", f, "--out", one, "--quiet", "--threads", str(cores)])
    out["one_process_wall_s"] = w1
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    mpi = os.path.join(tmp, "id-mpi")
    t = time.perf_counter()
    p = subprocess.run(["mpirun", "--oversubscribe", "-np", "3", EXE, "campaign", f, "--out", mpi, "--quiet",
                        "--threads", "1"], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out["mpi3_wall_s"] = time.perf_counter() - t
    out["mpi3_rc"] = p.returncode
    kill = os.path.join(tmp, "id-kill")
    delay = random.Random(os.getpid()).uniform(0.1, 0.9) * w1
    q = subprocess.Popen([EXE, "campaign", f, "--out", kill, "--quiet", "--threads", str(cores)],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(delay)
    q.kill()
    q.wait()
    done_at_kill = rows(os.path.join(kill, "campaign.sqlite")).count("'done'")
    sh([EXE, "campaign", f, "--out", kill, "--quiet", "--threads", str(cores)])
    ref = rows(os.path.join(one, "campaign.sqlite"))
    out.update({"kill_at_s": delay, "done_at_kill": done_at_kill, "rows": ref.count("\n") - 1,
                "mpi3_identical": rows(os.path.join(mpi, "campaign.sqlite")) == ref,
                "kill_resume_identical": rows(os.path.join(kill, "campaign.sqlite")) == ref})
    print(f"{os.path.relpath(src, ROOT)}: {out['rows']} rows; 3 MPI ranks identical: {out['mpi3_identical']} "
          f"({out['mpi3_wall_s']:.1f} s against {w1:.1f} s); kill -9 at {delay:.1f} s ({done_at_kill} done) and resumed "
          f"identical: {out['kill_resume_identical']}", flush=True)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=64)
    ap.add_argument("--out")
    ap.add_argument("--cores", type=int, default=os.cpu_count())
    ap.add_argument("--identity", action="store_true",
                    help="also: 1 process against 3 MPI ranks against a kill -9 and resume (the centrifuge campaign)")
    a = ap.parse_args()
    if not os.path.exists(EXE):
        sys.exit(f"{EXE}: not built (cmake --preset release && cmake --build --preset release)")
    tmp = tempfile.mkdtemp(prefix="mpsq-campaign-")
    try:
        res = []
        for c in ("centrifuge-cohesion.toml", "wave-slope-stiffness.toml"):
            r = measure(os.path.join(ROOT, "cases", "campaigns", c), a.samples, a.cores, tmp)
            res.append(r)
            print(f"{r['campaign']}: {r['samples']} samples on {r['cores']} cores: campaign {r['campaign_wall_s']:.1f} s "
                  f"({r['campaign_samples_per_hour']:.0f} samples/h, {r['campaign_particle_steps_per_s']:.3g} "
                  f"particle-steps/s), one by one {r['one_by_one_wall_s']:.1f} s "
                  f"({r['one_by_one_samples_per_hour']:.0f}/h), ideal {r['ideal_wall_s']:.1f} s: "
                  f"{r['speedup_vs_one_by_one']:.2f}x one by one, {100 * r['efficiency_vs_ideal']:.0f} % of ideal; "
                  f"early stop {r['early_stop_wall_s']:.1f} s, "
                  f"{100 * r['early_stop_saved_particle_steps_share']:.0f} % of the particle-steps saved", flush=True)
        ident = identity(os.path.join(ROOT, "cases", "campaigns", "centrifuge-cohesion.toml"), a.samples, a.cores,
                         tmp) if a.identity else None
        if a.out:
            os.makedirs(a.out, exist_ok=True)
            with open(os.path.join(a.out, "throughput.json"), "w") as f:
                json.dump({"load_average_at_end": os.getloadavg(), "results": res, "identity": ident}, f, indent=1)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
