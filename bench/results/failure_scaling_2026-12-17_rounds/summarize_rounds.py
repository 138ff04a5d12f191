# usage: /usr/bin/python3 summarize_rounds.py [DIR]  (DIR: a folder of rounds_<r>.json; default this one)
import json,glob,os,sys,statistics as st
data={}
files=sorted(glob.glob(os.path.join(sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__)), 'rounds_[0-9]*.json')))
for f in files:
    d=json.load(open(f))
    for b in d['benchmarks']:
        _,var,N,t=b['run_name'].split('/')
        data.setdefault((var,int(t)),{}).setdefault(int(N),[]).append(b['ns_per_particle_step'])
print(f"# {len(files)} rounds, each a fresh process running every size once (min_time 0.3 s); ns per particle-step")
print("# best of the rounds (the machine without interference), then the median of the rounds")
print("variant/threads       stat     5k      20k      80k     320k   320k/5k   max/min")
for key in sorted(data):
    r=data[key]
    for name,fn in (("best",min),("median",st.median)):
        v=[fn(r[n]) for n in (5000,20000,80000,320000)]
        print(f"{key[0]+'/'+str(key[1]):20s} {name:6s}" + "".join(f"{x:9.1f}" for x in v) + f"{v[3]/v[0]:9.2f}{max(v)/min(v):10.2f}")
