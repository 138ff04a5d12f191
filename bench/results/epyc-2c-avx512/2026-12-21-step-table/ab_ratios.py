import json, glob, statistics, sys, re, os
raw = sys.argv[1]
def load(kind, v, r):
    d = json.load(open(f"{raw}/{kind}_{v}_r{r}.json"))
    out = {}
    for b in d["benchmarks"]:
        n = b["name"]
        if kind == "kernels":
            if b.get("aggregate_name") == "median":
                out[n.replace("_median", "")] = b["real_time"]
        else:
            out[n] = b["ns_per_particle_step"] if "ns_per_particle_step" in b else b["real_time"]
    return out
rounds = sorted({int(re.search(r"_r(\d+)\.json", f).group(1)) for f in glob.glob(f"{raw}/*_new_r*.json")})
for kind in ["kernels", "failure"]:
    names = None
    table = {}
    for r in rounds:
        try:
            b, n = load(kind, "base", r), load(kind, "new", r)
        except FileNotFoundError:
            continue
        for k in n:
            if k in b:
                table.setdefault(k, []).append((r, b[k], n[k], n[k] / b[k]))
    unit = "real time median of 3 (us)" if kind == "kernels" else "ns per particle step"
    print(f"\n{kind}: new/base per round ({unit}; <1: new faster)")
    print(f"{'benchmark':34s} " + " ".join(f"r{r:<6d}" for r in rounds) + " median")
    for k, rows in table.items():
        ratios = [x[3] for x in rows]
        print(f"{k:34s} " + " ".join(f"{x:<7.3f}" for x in ratios) + f" {statistics.median(ratios):.3f}")
