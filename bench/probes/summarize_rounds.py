# usage: /usr/bin/python3 bench/probes/summarize_rounds.py [DIR]  (DIR: a folder of rounds_<r>.json; default
# bench/results/epyc-2c-avx512/2026-12-17-failure-scaling/failure_scaling_2026-12-17_rounds)
# Per variant and thread count: the best and the median over the rounds of each size, their
# 320k/5k and max/min; and the max/min within each round (sizes run one after the other in one
# process), as its median and range over the rounds: a control for the host's noise (the
# elastic step's is the noise itself).
import json,glob,os,sys,statistics as st
data={}
rounds={}
DEFAULT=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'results', 'epyc-2c-avx512', '2026-12-17-failure-scaling', 'failure_scaling_2026-12-17_rounds')
files=sorted(glob.glob(os.path.join(sys.argv[1] if len(sys.argv) > 1 else DEFAULT, 'rounds_[0-9]*.json')))
for r,f in enumerate(files):
    d=json.load(open(f))
    for b in d['benchmarks']:
        _,var,N,t=b['run_name'].split('/')
        data.setdefault((var,int(t)),{}).setdefault(int(N),[]).append(b['ns_per_particle_step'])
        rounds.setdefault((var,int(t)),{}).setdefault(r,{})[int(N)]=b['ns_per_particle_step']
sizes=(5000,20000,80000,320000)
print(f"# {len(files)} rounds, each a fresh process running every size once (min_time 0.3 s); ns per particle-step")
print("# best of the rounds (the machine without interference), then the median of the rounds")
print("variant/threads       stat     5k      20k      80k     320k   320k/5k   max/min")
for key in sorted(data):
    r=data[key]
    for name,fn in (("best",min),("median",st.median)):
        v=[fn(r[n]) for n in sizes]
        print(f"{key[0]+'/'+str(key[1]):20s} {name:6s}" + "".join(f"{x:9.1f}" for x in v) + f"{v[3]/v[0]:9.2f}{max(v)/min(v):10.2f}")
print("# max/min within each round: median [lowest, highest] over the rounds")
for key in sorted(rounds):
    q=[max(v.values())/min(v.values()) for v in rounds[key].values() if all(n in v for n in sizes)]
    if q: print(f"{key[0]+'/'+str(key[1]):20s} {st.median(q):5.2f} [{min(q):.2f}, {max(q):.2f}]")
