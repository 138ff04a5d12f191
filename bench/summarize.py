#!/usr/bin/env python3
"""bench/summarize.py: Markdown summary of one bench_kernels JSON run (and,
optionally, the LAMMPS CSV written by bench/lammps/run_lammps.sh in the same
invocation).

usage: summarize.py --json RUN.json [--json FOCUSED.json ...] [--lammps RUN.csv]
                    [--command CMD] [--load-before X] [--load-after Y]

Several --json files are merged, a later file replacing the figures of the
benchmarks it contains (e.g. a full run, then a more-repeated run of the
headline benchmarks).

"best" is the least disturbed repetition (the "max" aggregate of a rate, the
"min" of a time), "median" the median aggregate; with a single repetition
both are that run. Fractions of bandwidth use the BM_StreamTriad figure of
the same thread count from the same run.
"""
import argparse
import csv
import json
import os
import re
import sys
from collections import defaultdict


def load_runs(path):
    with open(path) as f:
        doc = json.load(f)
    per = defaultdict(dict)  # run_name -> {aggregate or 'iter': [entries]}
    for b in doc.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        if b.get("run_type") == "aggregate":
            per[name][b["aggregate_name"]] = b
        else:
            per[name].setdefault("iters", []).append(b)
    return doc.get("context", {}), per


def stat(per, name, field, which="best"):
    """best / median of a counter (rate: larger is better)."""
    r = per.get(name)
    if not r:
        return None
    if which == "best":
        if "max" in r and field in r["max"]:
            return r["max"][field]
        vals = [e[field] for e in r.get("iters", []) if field in e]
        return max(vals) if vals else None
    if "median" in r and field in r["median"]:
        return r["median"][field]
    vals = sorted(e[field] for e in r.get("iters", []) if field in e)
    return vals[len(vals) // 2] if vals else None


def label(per, name):
    r = per.get(name, {})
    for e in r.get("iters", []):
        if e.get("label"):
            return e["label"]
    return ""


def fmt(x, digits=3):
    if x is None:
        return "–"
    return f"{x:.{digits}e}"


def gbs(x):
    return "–" if x is None else f"{x / 1e9:.1f}"


def lammps_figures(path):
    """config -> (particle_steps_best, particle_steps_median, atoms, bonds); last row per config."""
    out = {}
    if not path or not os.path.exists(path):
        return out
    with open(path) as f:
        for row in csv.DictReader(f):
            try:
                out[row["config"]] = (float(row["particle_steps_per_s_best"]),
                                      float(row["particle_steps_per_s_median"]),
                                      row.get("atoms", ""), row.get("bonds", ""),
                                      row.get("loadavg_start", ""), row.get("loadavg_end", ""))
            except (KeyError, ValueError):
                pass
    return out


def machine():
    info = {}
    try:
        txt = os.popen("lscpu").read()
        for key in ("Model name", "CPU(s)", "Core(s) per socket", "Socket(s)", "Thread(s) per core"):
            m = re.search(rf"^{re.escape(key)}:\s*(.*)$", txt, re.M)
            if m:
                info[key] = m.group(1).strip()
        m = re.search(r"^Flags:\s*(.*)$", txt, re.M)
        flags = m.group(1).split() if m else []
        info["avx512"] = " ".join(f for f in flags if f.startswith("avx512")) or "none"
    except OSError:
        pass
    return info


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", required=True, action="append")
    ap.add_argument("--lammps")
    ap.add_argument("--command", default="")
    ap.add_argument("--load-before", default="")
    ap.add_argument("--load-after", default="")
    ap.add_argument("--note", action="append", default=[], help="extra 'item=value' rows")
    a = ap.parse_args()

    ctx, per = {}, {}
    for path in a.json:
        c, p = load_runs(path)
        ctx = ctx or c
        per.update(p)
    mach = machine()
    L = []
    w = L.append
    w(f"# mpsquake benchmarks on {os.uname().nodename}\n")
    w("| item | value |\n|---|---|")
    w(f"| date | {ctx.get('date', '?')} |")
    w(f"| machine | {mach.get('Model name', '?')}, {mach.get('CPU(s)', '?')} CPUs "
      f"({mach.get('Socket(s)', '?')} socket x {mach.get('Core(s) per socket', '?')} cores x "
      f"{mach.get('Thread(s) per core', '?')} threads) |")
    w(f"| avx512 flags | {mach.get('avx512', '?')} |")
    w(f"| kernels | best isa {ctx.get('best_isa', '?')}; lattice {ctx.get('lattice', '?')} |")
    w(f"| self-check | {ctx.get('selfcheck', 'not run')} |")
    w(f"| load average (1 min) | {a.load_before} before, {a.load_after} after |")
    w(f"| command | `{a.command.replace('|', chr(92) + '|')}` |")
    for note in a.note:
        k, _, v = note.partition("=")
        w(f"| {k} | {v} |")
    w(f"| raw results | " + ", ".join(f"`bench/results/{os.path.basename(j)}`" for j in a.json)
      + (f", `bench/results/{os.path.basename(a.lammps)}`" if a.lammps and os.path.exists(a.lammps) else "") + " |")
    w("")
    w("Rates are per second of wall time. **best** = least disturbed repetition (max of the rate), "
      "**median** = median repetition. Compare figures within one run: the machine may be shared.\n")

    stream = {t: stat(per, f"BM_StreamTriad/{t}", "bytes_per_second") for t in (1, 2)}
    l3 = {t: stat(per, f"BM_L3Triad/{t}", "bytes_per_second") for t in (1, 2)}
    w("## Memory bandwidth (triad a = b + s c, 24 bytes per element)\n")
    w("| benchmark | 1 thread GB/s (best / median) | 2 threads GB/s (best / median) |\n|---|---|---|")
    for nm, d in (("BM_StreamTriad (3 x 256 MiB, DRAM)", "BM_StreamTriad"),
                  ("BM_L3Triad (3 x 8 MiB, cache)", "BM_L3Triad")):
        cells = []
        for t in (1, 2):
            cells.append(f"{gbs(stat(per, f'{d}/{t}', 'bytes_per_second'))} / "
                         f"{gbs(stat(per, f'{d}/{t}', 'bytes_per_second', 'median'))}")
        w(f"| {nm} | {cells[0]} | {cells[1]} |")
    w("")

    # ---- kernels
    # force_integrate_pass: removed in issue 13, still in older JSON runs
    kern_order = ["pressure_pass", "force_pass", "integrate_pass", "force_integrate_pass",
                  "bond_pass", "pressure_force_integrate_pass"]
    kern_rows = sorted({"/".join(n.split("/")[1:4]) for n in per if n.startswith("BM_Kernel/")},
                       key=lambda s: (kern_order.index(s.split("/")[0]) if s.split("/")[0] in kern_order
                                      else len(kern_order), s.split("/")[0],
                                      s.split("/")[1],
                                      ["scalar", "sse2", "avx2", "avx512"].index(s.split("/")[2])))
    if kern_rows:
        w("## Kernels: one pass over all particles (best of the repetitions)\n")
        w("bonds/s counts each physical bond once per pass; slot evals/s = 2 x bonds/s "
          "(the full list evaluates each bond from both ends). bytes/bond is the compulsory "
          "traffic model of bench_kernels.cpp (streamed per-particle and per-slot arrays, "
          "gathered neighbours as cache hits, no write-allocate); fraction = achieved "
          "bytes/s / BM_StreamTriad of the same thread count.\n")
        w("| kernel | real | isa | bytes/bond | 1T bonds/s | 1T slot evals/s | 1T GB/s | 1T fraction "
          "| 2T bonds/s | 2T slot evals/s | 2T GB/s | 2T fraction | 2T/1T |")
        w("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in kern_rows:
            k, real, isa = r.split("/")
            cells = []
            bpb = stat(per, f"BM_Kernel/{r}/1", "bytes_per_bond") or stat(per, f"BM_Kernel/{r}/2", "bytes_per_bond")
            bps = {}
            for t in (1, 2):
                n = f"BM_Kernel/{r}/{t}"
                bps[t] = stat(per, n, "bonds_per_second")
                se = stat(per, n, "slot_evals_per_second")
                by = stat(per, n, "bytes_per_second")
                fr = by / stream[t] if by and stream.get(t) else None
                cells += [fmt(bps[t]), fmt(se) if se else "–", gbs(by), "–" if fr is None else f"{fr:.2f}"]
            sp = f"{bps[2] / bps[1]:.2f}" if bps[1] and bps[2] else "–"
            w(f"| {k} | {real} | {isa} | {bpb:.1f} | " + " | ".join(cells) + f" | {sp} |")
        w("")

    # ---- elastic step + LAMMPS
    lmp = lammps_figures(a.lammps)
    lmp_t = {1: None, 2: None}
    lmp_src = {1: "", 2: ""}
    for cfg, t in (("serial", 1), ("omp1", 1), ("mpi2", 2), ("omp2", 2)):
        if cfg in lmp and (lmp_t[t] is None or lmp[cfg][0] > lmp_t[t][0]):
            lmp_t[t] = lmp[cfg]
            lmp_src[t] = cfg
    w("## Elastic step (elastic_solver::step, best isa)\n")
    w("| benchmark | particle-steps/s best | median | bonds/s best | GB/s (model) | fraction of STREAM "
      "| LAMMPS particle-steps/s (best) | mpsquake / LAMMPS |")
    w("|---|---|---|---|---|---|---|---|")
    for real in ("float", "double"):
        for t in (1, 2):
            n = f"BM_ElasticStep/{real}/{t}"
            if n not in per:
                continue
            ps = stat(per, n, "particle_steps_per_second")
            by = stat(per, n, "bytes_per_second")
            fr = by / stream[t] if by and stream.get(t) else None
            lm, ratio = "–", "–"
            if real == "double" and lmp_t[t]:
                lm = f"{fmt(lmp_t[t][0])} ({lmp_src[t]})"
                ratio = f"{ps / lmp_t[t][0]:.2f}" if ps else "–"
            w(f"| {n} | {fmt(ps)} | {fmt(stat(per, n, 'particle_steps_per_second', 'median'))} | "
              f"{fmt(stat(per, n, 'bonds_per_second'))} | {gbs(by)} | "
              f"{'–' if fr is None else f'{fr:.2f}'} | {lm} | {ratio} |")
    w("")
    if lmp:
        w("LAMMPS (bench/lammps/run_lammps.sh, same invocation): "
          + "; ".join(f"{c}: {fmt(v[0])} best, {fmt(v[1])} median particle-steps/s "
                      f"({v[2]} atoms, {v[3]} bonds, load {v[4]} -> {v[5]})" for c, v in lmp.items())
          + ". Target: BM_ElasticStep/double/2 >= LAMMPS on 2 cores (goal 2x).\n")
    else:
        w("LAMMPS: not run (bench/lammps/run_lammps.sh absent, or LAMMPS=0).\n")

    # ---- alternatives (BM_AltStep, BM_FusedStep, BM_LayoutStep: the prototypes of the
    # former bench/alt, removed in issue 13; still summarised from older JSON runs)
    alts = [n for n in per if n.startswith(("BM_ElasticStepLayout/", "BM_AltStep/", "BM_FusedStep/", "BM_LayoutStep/"))]
    if alts:
        w("## Step designs, double, best isa (particle-steps/s; ratio to BM_ElasticStep/double of the same thread count)\n")
        w("| design | deterministic | 1T best | 1T ratio | 2T best | 2T ratio | 2T/1T | note |")
        w("|---|---|---|---|---|---|---|---|")
        det = {"full_list": "bitwise, any thread count",
               "colour": "bitwise, any thread count (colour order)",
               "worker_buffers": "bitwise for a fixed thread count only",
               "worker_buffers_lattice": "bitwise for a fixed thread count only",
               "fused": "bitwise, any thread count"}
        base = {t: stat(per, f"BM_ElasticStep/double/{t}", "particle_steps_per_second") for t in (1, 2)}
        designs = [("full_list (library)", "BM_ElasticStep/double", "full_list")]
        order = {"BM_ElasticStepLayout": -1, "BM_AltStep": 0, "BM_FusedStep": 1, "BM_LayoutStep": 2}
        for n in sorted({"/".join(x.split("/")[:2]) for x in alts},
                        key=lambda s: (order[s.split("/")[0]], s)):
            kind = n.split("/")[1] if n.startswith("BM_AltStep") else "fused"
            title = n.replace("BM_ElasticStepLayout/", "library storage/").replace("BM_", "").replace("Step/", "/")
            designs.append((title, n, kind))
        for title, prefix, kind in designs:
            vals = {}
            for t in (1, 2):
                nm = f"{prefix}/{t}" if prefix == "BM_ElasticStep/double" else f"{prefix}/double/{t}"
                vals[t] = stat(per, nm, "particle_steps_per_second")
            note = label(per, f"{prefix}/2" if prefix == "BM_ElasticStep/double" else f"{prefix}/double/2")
            cells = []
            for t in (1, 2):
                cells += [fmt(vals[t]), f"{vals[t] / base[t]:.2f}" if vals[t] and base[t] else "–"]
            sp = f"{vals[2] / vals[1]:.2f}" if vals[1] and vals[2] else "–"
            w(f"| {title} | {det.get(kind, '?')} | " + " | ".join(cells) + f" | {sp} | {note} |")
        w("")
    print("\n".join(L))


if __name__ == "__main__":
    sys.exit(main())
