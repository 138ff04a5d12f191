#!/usr/bin/env bash
# mpsquake calibrate end to end (CTest cli_calibrate, about a minute):
#  - a collapse-stage target (the centrifuge case at D = 2 m, stage 2, the
#    cohesion in [10, 70] kPa): the target is met, the answer's evaluation
#    collapsed in stage 2, every evaluation is consistent with the reported
#    ends (below the lower end's bracket: an earlier stage; above the upper
#    end's: a later one or none), every evaluation is a row of the store, and
#    the rerun replays the search from the store without running anything;
#  - NLopt (BOBYQA) minimising an NRMSE in two unknowns: a block's shear
#    modulus and damping recovered from the receivers.csv of a run with
#    known values (300 MPa, 4 %);
#  - a macro-strength target (c', phi') of the biaxial test at D = 0.2 m:
#    met, the answer's envelope and misfit recomputed from the store's rows;
#  - bad calibration files refused naming the file and key.
#   test_calibrate.sh MPSQUAKE_EXE SOURCE_DIR
set -euo pipefail
EXE=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$TMP"

cat > stage.toml <<TOML
[calibration]
scene = "$SRC/cases/centrifuge-collapse.toml"
set = ["lattice.D=2"]
rel_tol = 0.05
parallel = 2
[[unknowns]]
key = "materials.soil.cohesion_kPa"
name = "c"
min = 10
max = 70
log = true
[target]
collapse_stage = 2
TOML
rc=0
"$EXE" calibrate stage.toml --out st > st.log 2>&1 || rc=$?
[[ $rc -eq 0 ]] || { cat st.log; fail "collapse-stage calibration: exit $rc"; }
/usr/bin/python3 - <<'PY' || { cat st.log; fail "collapse-stage calibration: results"; }
import csv, re, sqlite3, tomllib
ans = tomllib.load(open("st/answer.toml", "rb"))
c = ans["answer"]["c"]
lo, up = ans["interval"]["lower"], ans["interval"]["upper"]
rows = list(csv.DictReader(open("st/calibration.csv")))
ev = {float(r["c"]): float(r["collapse_stage"]) for r in rows}
assert ev[c] == 2, f"the answer {c} was evaluated with stage {ev.get(c)}"
assert lo[0] <= lo[1] <= c <= up[0] <= up[1], (lo, c, up)
for x, s in ev.items():
    if x < lo[0] or (x <= lo[0] and lo[0] < lo[1]):
        assert 0 < s < 2, f"c = {x} below the lower end gave stage {s}"
    if x > up[1] or (x >= up[1] and up[0] < up[1]):
        assert s == 0 or s > 2, f"c = {x} above the upper end gave stage {s}"
    if lo[1] <= x <= up[0]:
        assert s == 2, f"c = {x} inside the interval gave stage {s}"
assert (lo[1] - lo[0]) / lo[1] <= 0.05 * 1.01 + 1e-12 or lo[0] == lo[1] == 10, lo
db = sqlite3.connect("st/campaign.sqlite")
assert db.execute("select count(*) from samples where status = 'done'").fetchone()[0] == len(rows)
assert ans["cost"]["evaluations"] == len(rows) <= 40
print(f"ok: collapse stage 2 for c in [{lo[1]:.4g}, {up[0]:.4g}] kPa (ends within [{lo[0]:.4g}, {lo[1]:.4g}] and "
      f"[{up[0]:.4g}, {up[1]:.4g}]), answer {c:.4g}, {len(rows)} evaluations")
PY
cp st/answer.toml first-answer.toml
cp st/calibration.csv first-calibration.csv
"$EXE" calibrate stage.toml --out st > st2.log 2>&1 || { cat st2.log; fail "rerun"; }
grep -q "(0 run now" st2.log || { cat st2.log; fail "the rerun ran evaluations again"; }
# the same search and answer (all but the timing of this run and what was run now)
cmp <(grep -vE "^(wall_s|run_now)" first-answer.toml) <(grep -vE "^(wall_s|run_now)" st/answer.toml) ||
  fail "the rerun's answer differs"
cmp <(cut -d, -f1-4 first-calibration.csv) <(cut -d, -f1-4 st/calibration.csv) || fail "the rerun's search differs"
echo "ok: the rerun replays the search from the store (0 run now): the same evaluations and answer"
[[ -s st/calibration.png ]] || ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null || fail "no calibration.png"

# an ensemble per point: the median of 3 runs at c (1 - 0.5 %), c, c (1 + 0.5 %)
sed 's/^parallel = 2/parallel = 2\nensemble = 3\njitter = 0.005\nmax_evaluations = 8/' stage.toml > ens.toml
rc=0
"$EXE" calibrate ens.toml --out ens > ens.log 2>&1 || rc=$?
[[ $rc -le 1 ]] || { cat ens.log; fail "ensemble calibration: exit $rc"; }
/usr/bin/python3 - <<'PY' || { cat ens.log; fail "ensemble calibration: medians"; }
import csv, sqlite3
rows = list(csv.DictReader(open("ens/calibration.csv")))
n = sqlite3.connect("ens/campaign.sqlite").execute("select count(*) from samples").fetchone()[0]
assert len(rows) < n <= 3 * len(rows), (n, len(rows))  # members clipped to a bound coincide
for r in rows:
    m = [float(x) for x in r["members"].split()]
    key = lambda s: float("inf") if s == 0 else s
    med = sorted(m, key=key)[1]
    assert float(r["collapse_stage"]) == med, (r, med)
print(f"ok: ensembles of 3: {len(rows)} points, {n} runs, medians of the members as recorded")
PY

# NLopt: recover G and h of a block from a run's receivers.csv
cp "$SRC/tests/data/block.toml" block.toml
"$EXE" run block.toml --out ref --no-plots --quiet --set materials.soil.shear_modulus_MPa=300 \
  --set materials.soil.damping_percent=4 > /dev/null
cat > fit.toml <<TOML
[calibration]
scene = "block.toml"
rel_tol = 1e-3
max_evaluations = 60
[[unknowns]]
key = "materials.soil.shear_modulus_MPa"
name = "G"
min = 100
max = 1000
log = true
[[unknowns]]
key = "materials.soil.damping_percent"
name = "h"
min = 1
max = 10
[target]
minimise = true
metric = { name = "nrmse", kind = "nrmse", receiver = "top", component = "x", reference = "ref/receivers.csv", column = "top_ax" }
TOML
rc=0
"$EXE" calibrate fit.toml --out fit > fit.log 2>&1 || rc=$?
[[ $rc -eq 0 ]] || { cat fit.log; fail "NLopt calibration: exit $rc"; }
/usr/bin/python3 - <<'PY' || { tail -5 fit.log; fail "NLopt calibration: not recovered"; }
import tomllib
a = tomllib.load(open("fit/answer.toml", "rb"))
G, h = a["answer"]["G"], a["answer"]["h"]
assert abs(G / 300 - 1) < 0.01 and abs(h / 4 - 1) < 0.03, (G, h)
print(f"ok: NLopt recovered G = {G:.5g} MPa (300), h = {h:.4g} % (4) in {a['cost']['evaluations']} evaluations")
PY

# a macro-strength target: the micro cohesion of the biaxial test at D = 0.2 m
# (10 x 20 particles, about 1 s an envelope) whose fitted envelope is the
# one of a reference run at micro c = 100 kPa (phi 30 deg)
cat > env.toml <<TOML
[campaign]
scene = "$SRC/cases/biaxial.toml"
set = ["lattice.D=0.2"]
design = "grid"
[[parameters]]
key = "biaxial.confining_kPa"
name = "confining_kPa"
values = [50, 100, 200, 400]
[[metrics]]
name = "q"
kind = "biaxial_peak"
TOML
"$EXE" campaign env.toml --out env --quiet > env.log 2>&1 || { cat env.log; fail "reference envelope"; }
read -r TC TP < <(/usr/bin/python3 - <<'PY'
import math, sqlite3
rows = sorted(sqlite3.connect("env/campaign.sqlite").execute("select confining_kPa, q from samples"))
s = [a + q / 2 for a, q in rows]; t = [q / 2 for _, q in rows]
ms, mt = sum(s) / 4, sum(t) / 4
b = sum((x - ms) * (y - mt) for x, y in zip(s, t)) / sum((x - ms) ** 2 for x in s)
print(f"{(mt - b * ms) / math.cos(math.asin(b)):.10g} {math.degrees(math.asin(b)):.10g}")
PY
)
cat > macro.toml <<TOML
[calibration]
scene = "$SRC/cases/biaxial.toml"
set = ["lattice.D=0.2"]
rel_tol = 0.02
max_evaluations = 25
[[unknowns]]
key = "materials.soil.cohesion_kPa"
name = "c"
min = 40
max = 400
log = true
[target]
macro_strength = { cohesion_kPa = $TC, friction_deg = $TP }
confining_kPa = [50, 100, 200, 400]
TOML
rc=0
"$EXE" calibrate macro.toml --out macro > macro.log 2>&1 || rc=$?
[[ $rc -eq 0 ]] || { cat macro.log; fail "macro-strength calibration: exit $rc"; }
/usr/bin/python3 - "$TC" "$TP" <<'PY' || { cat macro.log; fail "macro-strength calibration: results"; }
import csv, math, sqlite3, sys, tomllib
tc, tp = float(sys.argv[1]), float(sys.argv[2])
a = tomllib.load(open("macro/answer.toml", "rb"))
c, m = a["answer"]["c"], a["macro"]
rows = list(csv.DictReader(open("macro/calibration.csv")))
db = sqlite3.connect("macro/campaign.sqlite")
assert db.execute("select count(*) from samples where status = 'done'").fetchone()[0] == 4 * len(rows)
# the answer's envelope and misfit, recomputed from its four rows of the store
q = dict(db.execute("select confining_kPa, biaxial_peak from samples where c = ?", (c,)).fetchall())
assert sorted(q) == [50, 100, 200, 400], q
s3 = sorted(q); s = [x + q[x] / 2 for x in s3]; t = [q[x] / 2 for x in s3]
ms, mt = sum(s) / 4, sum(t) / 4
b = sum((x - ms) * (y - mt) for x, y in zip(s, t)) / sum((x - ms) ** 2 for x in s)
phi = math.asin(b); coh = (mt - b * ms) / math.cos(phi)
assert abs(coh / m["cohesion_kPa"] - 1) < 1e-9 and abs(math.degrees(phi) - m["friction_deg"]) < 1e-9, (coh, m)
qp = lambda c, p, x: 2 * (c * math.cos(math.radians(p)) + x * math.sin(math.radians(p))) / (1 - math.sin(math.radians(p)))
mis = math.sqrt(sum(((qp(coh, math.degrees(phi), x) - qp(tc, tp, x)) / qp(tc, tp, x)) ** 2 for x in s3) / 4)
assert abs(mis - m["misfit"]) < 1e-6 * max(mis, 1e-3) + 1e-9 and mis <= 0.02, (mis, m["misfit"])
assert [q[x] for x in s3] == m["q_peak_kPa"] or all(abs(u / v - 1) < 1e-9 for u, v in zip([q[x] for x in s3], m["q_peak_kPa"]))
best = min(float(r["misfit"]) for r in rows)
assert abs(best - m["misfit"]) <= 1e-6 * best + 1e-9, (best, m["misfit"])
print(f"ok: macro strength c' = {coh:.4g} kPa, phi' = {math.degrees(phi):.4g} deg (target {tc:.4g}, {tp:.4g}) "
      f"at micro c = {c:.4g} kPa, misfit {mis:.3g}, {len(rows)} evaluations of 4 tests")
PY
"$EXE" calibrate macro.toml --out macro > macro2.log 2>&1 || { cat macro2.log; fail "macro rerun"; }
grep -q "(0 run now" macro2.log || { cat macro2.log; fail "the macro rerun ran evaluations again"; }

# bad files
bad() {
  printf '%s\n' "$3" > "$1.toml"
  local rc=0
  "$EXE" calibrate "$1.toml" --out "bad-$1" > "$1.log" 2>&1 || rc=$?
  [[ $rc -eq 2 ]] || { cat "$1.log"; fail "$1: exit $rc, expected 2"; }
  grep -qF -- "$2" "$1.log" || { cat "$1.log"; fail "$1: message lacks '$2'"; }
  echo "ok: $1: $(head -c 160 "$1.log")"
}
HEAD="[calibration]
scene = \"$SRC/cases/centrifuge-collapse.toml\"
[[unknowns]]
key = \"materials.soil.cohesion_kPa\"
min = 10
max = 100"
bad two_targets "target.value: expected nothing beside collapse_stage" "$HEAD
[target]
collapse_stage = 2
value = 3"
bad stage_range "target.collapse_stage: expected a stage of the table motion (1 to 7), got 9" "$HEAD
[target]
collapse_stage = 9"
bad no_target "target: expected the [target] table" "$HEAD"
bad macro_not_biaxial "target.macro_strength: expected a biaxial scene (a [biaxial] section)" "$HEAD
[target]
macro_strength = { cohesion_kPa = 300, friction_deg = 50 }"
bad macro_one_sigma3 "target.confining_kPa: expected at least two confining pressures" "$HEAD
[target]
macro_strength = { cohesion_kPa = 300, friction_deg = 50 }
confining_kPa = [100]"
bad macro_phi "target.macro_strength.friction_deg: expected the macro friction angle phi' in [0, 90) degrees, got 95" "$HEAD
[target]
macro_strength = { cohesion_kPa = 300, friction_deg = 95 }"
echo "all calibration checks passed"
