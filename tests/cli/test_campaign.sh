#!/usr/bin/env bash
# mpsquake campaign end to end (CTest cli_campaign, about a minute on 2 cores):
#  - a grid of 6 centrifuge samples (D = 2 m, early stop, checkpoints every
#    0.2 s) run once: the reference store;
#  - killed with SIGKILL at once and at three random moments and resumed each time, stopped
#    with SIGINT once (exit 130) and resumed, run as 2 shards and merged, and
#    (built with MPI) on 3 MPI ranks: every store holds the reference's rows
#    (tests/cli/campaign_rows.py: all columns but wall time, host, dates);
#  - a campaign file changed under finished samples is refused with the
#    reason; bad campaign files are refused naming the file, line and key;
#  - a folder of accelerograms as an axis, with time series and an NRMSE
#    against the receivers.csv of `mpsquake run` of the same sample (0 to the
#    CSV's digits), and --report (report.csv, one PNG per metric and parameter).
#   test_campaign.sh MPSQUAKE_EXE SOURCE_DIR
set -euo pipefail
EXE=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
ROWS="/usr/bin/python3 $SRC/tests/cli/campaign_rows.py"
cd "$TMP"

cat > grid.toml <<TOML
[campaign]
scene = "$SRC/cases/centrifuge-collapse.toml"
set = ["lattice.D=2"]
design = "grid"
checkpoint_s = 0.2

[[parameters]]
key = "materials.soil.cohesion_kPa"
name = "cohesion"
values = [30, 90, 200]

[[parameters]]
key = "materials.soil.friction_deg"
name = "phi"
values = [25, 35]

[[metrics]]
name = "stage"
kind = "collapse_stage"

[[metrics]]
name = "t_collapse"
kind = "collapse_time"
TOML

t0=$(date +%s.%N)
"$EXE" campaign grid.toml --out ref --quiet > ref.log
t1=$(date +%s.%N)
$ROWS ref/campaign.sqlite > ref.rows
[[ $(grep -c "'done'" ref.rows) -eq 6 ]] || { cat ref.rows; fail "reference: expected 6 done samples"; }
stages=$(sqlite3 ref/campaign.sqlite "select group_concat(stage) from (select stage from samples order by idx)" 2>/dev/null ||
         /usr/bin/python3 -c "import sqlite3; print(','.join(str(r[0]) for r in sqlite3.connect('ref/campaign.sqlite').execute('select stage from samples order by idx')))")
echo "ok: reference, 6 samples in $(awk -v a=$t0 -v b=$t1 'BEGIN{printf "%.1f", b-a}') s; collapse stages by index: $stages"
# stronger soil collapses later: the stage never falls as the cohesion rises
/usr/bin/python3 - <<'PY' || fail "collapse stage not monotone in cohesion"
import sqlite3
rows = sqlite3.connect("ref/campaign.sqlite").execute("select phi, cohesion, stage, early_stop from samples").fetchall()
for phi in (25, 35):
    s = [r[2] if r[2] > 0 else 99 for r in sorted(x for x in rows if x[0] == phi)]
    assert s == sorted(s), (phi, s)
assert any(r[3] for r in rows), "no sample stopped early"
PY

same() {  # same NAME DIR: the store's rows are the reference's
  $ROWS "$2/campaign.sqlite" > "$1.rows"
  cmp -s ref.rows "$1.rows" || { diff ref.rows "$1.rows" | head -20; fail "$1: rows differ from the reference"; }
}

# SIGKILL at random moments, then resume
RANDOM=${CAMPAIGN_SEED:-$$}
for k in 1 2 3 4; do
  # the first kill comes before the store or a checkpoint can exist; the others at random moments
  delay=$(awk -v k=$k -v r=$RANDOM -v w=$(awk -v a=$t0 -v b=$t1 'BEGIN{print b-a}') \
            'BEGIN{printf "%.2f", k == 1 ? 0.02 : 0.2 + (r / 32767) * 0.8 * w}')
  rm -rf kill
  "$EXE" campaign grid.toml --out kill --quiet > /dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -9 $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  before=$( ($ROWS kill/campaign.sqlite 2>/dev/null || true) | grep -c "'done'" || true)
  ck=$( (ls kill/checkpoints 2>/dev/null || true) | wc -l)
  "$EXE" campaign grid.toml --out kill --quiet > kill.log 2>&1 || { cat kill.log; fail "resume after kill -9 at $delay s"; }
  same kill$k kill
  echo "ok: kill -9 at $delay s ($before done, $ck checkpoints left), resumed: the reference's rows"
done

# SIGINT: exit 130, checkpoints kept, resumed
rm -rf int
"$EXE" campaign grid.toml --out int --quiet > int.log 2>&1 &
pid=$!
sleep "$(awk -v a=$t0 -v b=$t1 'BEGIN{printf "%.2f", 0.4 * (b - a)}')"  # part way, on any machine
kill -INT $pid
rc=0
wait $pid || rc=$?
[[ $rc -eq 130 ]] || { cat int.log; fail "SIGINT: exit $rc, expected 130"; }
grep -q "resume" int.log || { cat int.log; fail "SIGINT: no word on resuming"; }
"$EXE" campaign grid.toml --out int --quiet > /dev/null
same int int
echo "ok: SIGINT stops (exit 130) and the rerun resumes to the reference's rows"

# shards, merged
"$EXE" campaign grid.toml --out s1 --shard 1/2 --quiet --threads 1 > /dev/null
"$EXE" campaign grid.toml --out s2 --shard 2/2 --quiet --threads 1 > /dev/null
[[ $($ROWS s1/campaign.sqlite | grep -c "'done'") -eq 3 ]] || fail "shard 1/2: expected 3 samples"
"$EXE" campaign grid.toml --out merged --merge s1 s2 > /dev/null
same merged merged
echo "ok: --shard 1/2 and 2/2 merged: the reference's rows"

# MPI ranks (when built with MPI)
if "$EXE" campaign --help | grep -q "mpirun -np" && command -v mpirun > /dev/null; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  timeout 300 mpirun --oversubscribe -np 3 "$EXE" campaign grid.toml --out mpi --quiet --threads 1 > mpi.log 2>&1 ||
    { cat mpi.log; fail "mpirun -np 3"; }
  same mpi mpi
  ranks=$(/usr/bin/python3 -c "import sqlite3; print(len(set(r[0] for r in sqlite3.connect('mpi/campaign.sqlite').execute('select host from samples'))))")
  [[ $ranks -eq 2 ]] || fail "mpirun -np 3: samples ran on $ranks ranks, expected the 2 workers"
  echo "ok: mpirun -np 3 (2 workers): the reference's rows"
else
  echo "note: built without MPI: the mpirun case not run"
fi

# a change under finished samples is refused, with the reason; an added sample is not
sed 's/values = \[30, 90, 200\]/values = [30, 90, 201]/' grid.toml > changed.toml
rc=0
"$EXE" campaign changed.toml --out ref --quiet > changed.log 2>&1 || rc=$?
[[ $rc -eq 2 ]] && grep -qE "refused: sample [45] \(materials.soil.cohesion_kPa=200 .*now resolves to another scene" changed.log ||
  { cat changed.log; fail "a changed finished sample: exit $rc"; }
sed 's/name = "t_collapse"/name = "t_c"/' grid.toml > metric.toml
rc=0
"$EXE" campaign metric.toml --out ref --quiet > metric.log 2>&1 || rc=$?
[[ $rc -eq 2 ]] && grep -q "recorded other metrics" metric.log || { cat metric.log; fail "a changed metric: exit $rc"; }
echo "ok: changed samples and metrics refused: $(head -c 150 changed.log)"

# bad campaign files: file, line, key
bad() {  # bad NAME EXPECTED_TEXT TOML
  printf '%s\n' "$3" > "$1.toml"
  local rc=0
  "$EXE" campaign "$1.toml" --out "bad-$1" > "$1.log" 2>&1 || rc=$?
  [[ $rc -eq 2 ]] || { cat "$1.log"; fail "$1: exit $rc, expected 2"; }
  grep -qF -- "$2" "$1.log" || { cat "$1.log"; fail "$1: message lacks '$2'"; }
  [[ ! -e "bad-$1/campaign.sqlite" ]] || fail "$1: a store was written"
  echo "ok: $1: $(head -c 170 "$1.log")"
}
HEAD="[campaign]
scene = \"$SRC/cases/centrifuge-collapse.toml\""
METRIC='[[metrics]]
name = "s"
kind = "collapse_stage"'
bad unknown_key "unknown_key.toml:3:1: campaign.sampels: expected a key of [campaign]" "$HEAD
sampels = 3
$METRIC"
bad design "campaign.design: expected one of" "$HEAD
design = \"latin\"
$METRIC"
bad bounds "parameters[0].max: expected a bound above min = 5" "$HEAD
design = \"lhs\"
samples = 4
[[parameters]]
key = \"lattice.D\"
min = 5
max = 1
$METRIC"
bad receiver "metrics[0].receiver: expected a receiver of" "$HEAD
[[metrics]]
name = \"p\"
kind = \"peak_acceleration\"
receiver = \"summit\""
bad sample_scene "sample 1 (materials.soil.cohesion_kPa=-5)" "$HEAD
[[parameters]]
key = \"materials.soil.cohesion_kPa\"
values = [10, -5]
$METRIC"
bad no_scene "no_scene.toml: campaign.scene: nowhere.toml: expected a readable scene file" "[campaign]
scene = \"nowhere.toml\"
$METRIC"

# a folder of motions as an axis, time series, NRMSE against mpsquake run, the report
mkdir motions
/usr/bin/python3 - <<'PY'
import math
for k, (f, a) in enumerate([(3.0, 0.5), (5.0, 1.0)]):
    with open(f"motions/m{k}.csv", "w") as out:
        for i in range(401):
            t = i * 0.005
            out.write(f"{t:.3f} {a * math.sin(2 * math.pi * f * t) * math.exp(-((t - 0.6) / 0.3) ** 2):.6e}\n")
PY
cp "$SRC/tests/data/block.toml" block.toml
"$EXE" run block.toml --out run1 --no-plots --quiet --set 'input.x={kind = "file", path = "motions/m1.csv"}' \
  --set 'materials.soil.shear_modulus_MPa=300' > /dev/null
cat > motions.toml <<TOML
[campaign]
scene = "block.toml"
time_series = true
[[parameters]]
key = "materials.soil.shear_modulus_MPa"
name = "G"
values = [200, 300]
[motions]
key = "input.x"
folder = "motions"
extensions = [".csv"]
[[metrics]]
name = "peak_ax"
kind = "peak_acceleration"
receiver = "top"
component = "x"
[[metrics]]
name = "u_peak"
kind = "peak_displacement"
receiver = "top"
[[metrics]]
name = "nrmse_run1"
kind = "nrmse"
receiver = "top"
component = "x"
reference = "run1/receivers.csv"
column = "top_ax"
TOML
"$EXE" campaign motions.toml --out mo --quiet --report > mo.log 2>&1 || { cat mo.log; fail "motions campaign"; }
/usr/bin/python3 - <<'PY' || fail "motions campaign: rows"
import sqlite3, h5py, numpy as np
rows = sqlite3.connect("mo/campaign.sqlite").execute(
    "select idx, G, motion, peak_ax, u_peak, nrmse_run1, series from samples order by idx").fetchall()
assert [(r[0], r[1], r[2]) for r in rows] == [(0, 200, "m0.csv"), (1, 200, "m1.csv"), (2, 300, "m0.csv"), (3, 300, "m1.csv")], rows
same = rows[3]  # the sample mpsquake run ran
assert same[5] < 1e-5, f"NRMSE against the same run's receivers.csv: {same[5]}"
assert all(r[5] > 0.05 for r in rows[:3]), [r[5] for r in rows]
assert rows[1][3] > rows[0][3], "the stronger motion gives the larger peak"
with h5py.File(f"mo/series/{same[6]}") as f:
    ax = f["acc"][:, 0, 0]
    t = f["t"][:]
ref = np.loadtxt("run1/receivers.csv", delimiter=",", skiprows=1)
assert np.allclose(ref[:, 0], t) and np.allclose(ref[:, 1], ax, rtol=1e-6, atol=1e-9), "series against receivers.csv"
assert abs(np.max(np.abs(ax)) - same[3]) < 1e-12
print(f"ok: motions axis: peak ax {[round(r[3], 4) for r in rows]}, NRMSE against mpsquake run {same[5]:.2e}")
PY
[[ $(wc -l < mo/report.csv) -eq 5 ]] || fail "report.csv: expected a header and 4 rows"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  ls mo/report-*.png > /dev/null 2>&1 || { cat mo.log; fail "--report: no PNG"; }
  echo "ok: --report: report.csv and $(ls mo/report-*.png | wc -l) PNGs"
fi
echo "all campaign checks passed"
