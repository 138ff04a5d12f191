#!/bin/bash
# usage: ab2.sh "isa real" rounds bin1 bin2 ...: best-of-rounds per pass (each run: min over 150 reps)
cfg=$1; rounds=$2; shift 2
for r in $(seq $rounds); do for b in "$@"; do nice -n -15 ./$b $cfg 150 | tail -1 | awk -v b=$b '{print b, $0}'; done; done | python3 -c '
import sys,re,collections
best=collections.defaultdict(lambda:[1e9,1e9,1e9])
for l in sys.stdin:
    b=l.split()[0]; v=[float(x) for x in re.findall(r"\(([0-9.]+) ns/p", l)]; st=float(re.search(r"step ([0-9.]+) ns/p",l).group(1))
    bb=best[b]; bb[0]=min(bb[0],v[0]); bb[1]=min(bb[1],v[1]); bb[2]=min(bb[2],st)
for b,v in best.items(): print("%-10s bond %.1f  pfi %.1f  step %.1f ns/particle-step (best of each)" % (b,*v))
'
