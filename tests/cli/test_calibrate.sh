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
echo "all calibration checks passed"
