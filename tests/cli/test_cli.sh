#!/usr/bin/env bash
# The mpsquake program end to end (CTest cli_run): a short run of the 1-D
# column writes every result file; a bad --set is refused naming the key; a
# run stopped by SIGTERM half way leaves readable .part files marked
# interrupted. The hostile cases of the result directory: test_hostile_out.sh.
#   test_cli.sh MPSQUAKE_EXE SOURCE_DIR
set -euo pipefail
EXE=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# 1. a short run (D = 4 m, 1 s: the Ricker pulse reaches the surface): files,
# header, sample count, plots
"$EXE" run "$SRC/cases/column-1d.toml" --out "$TMP/a" --set run.duration_s=1.0 \
  --set lattice.D=4 --set output.snapshot_dt_s=0.25 > "$TMP/a.log" 2>&1 || { cat "$TMP/a.log"; fail "short run failed"; }
for f in receivers.csv result.h5 result.xmf receivers.png; do
  [[ -s "$TMP/a/$f" ]] || fail "missing $f"
done
head -1 "$TMP/a/receivers.csv" | grep -qxF 't [s],surface_ax [m/s2],surface_ay [m/s2]' || fail "receivers.csv header: $(head -1 "$TMP/a/receivers.csv")"
rows=$(grep -vc '^[#t]' "$TMP/a/receivers.csv")
[[ $rows -eq 201 ]] || fail "receivers.csv: expected 201 samples (0 to 1 s every 5 ms), got $rows"
/usr/bin/python3 - "$TMP/a/result.h5" <<'PY' || fail "result.h5 check"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    t = f["receivers/t"][...]
    a = f["receivers/acceleration"][...]
    assert t.shape[0] == 201 and abs(t[-1] - 1.0) < 1e-9, t.shape
    assert a.shape == (201, 1, 2), a.shape
    assert np.all(np.isfinite(a)) and np.abs(a).max() > 1.0, "no motion at the surface"
    assert len(f["snapshots"]) == 5, list(f["snapshots"])  # t = 0, 0.25, ..., 1.0
    print("result.h5 ok:", a.shape, "peak", float(np.abs(a).max()))
PY
echo "ok: short run"

# 2. a bad value is refused before anything runs, naming the key
if "$EXE" run "$SRC/cases/column-1d.toml" --out "$TMP/b" --set 'materials.rock.poisson=0.6' \
     > "$TMP/b.log" 2>&1; then fail "poisson 0.6 accepted"; fi
grep -q "poisson" "$TMP/b.log" || { cat "$TMP/b.log"; fail "message does not name poisson"; }
[[ ! -e "$TMP/b/result.h5" ]] || fail "a refused scene wrote results"
echo "ok: bad value refused: $(grep -m1 poisson "$TMP/b.log")"

# 3. SIGTERM half way: exit 130, files readable up to the stop, marked interrupted
"$EXE" run "$SRC/cases/column-1d.toml" --out "$TMP/c" --set run.duration_s=60 --no-plots \
  > "$TMP/c.log" 2>&1 &
pid=$!
# wait (up to 2 min: the scalar build on a busy machine is slow) for 20 samples
for _ in $(seq 600); do
  [[ -s "$TMP/c/receivers.csv.part" ]] && (( $(wc -l < "$TMP/c/receivers.csv.part") > 20 )) && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.2
done
kill -TERM $pid
set +e
wait $pid
rc=$?
set -e
[[ $rc -eq 130 ]] || { cat "$TMP/c.log"; fail "interrupted run: exit $rc, expected 130"; }
# the files keep their .part names (docs/result-files.md): nothing looks complete
for f in result.h5 receivers.csv result.xmf receivers.png; do
  [[ ! -e "$TMP/c/$f" ]] || fail "interrupted run: $f has the name of a complete run"
done
grep -q "partial results of the stopped run" "$TMP/c.log" || { cat "$TMP/c.log"; fail "no partial-results line"; }
/usr/bin/python3 - "$TMP/c/result.h5.part" "$TMP/c/receivers.csv.part" <<'PY' || fail "interrupted files"
import sys, h5py, numpy as np
rows = [l for l in open(sys.argv[2]) if l[0] not in "#t"]
with h5py.File(sys.argv[1], "r") as f:
    n = f["receivers/t"].shape[0]
    attrs = dict(f.attrs)
    done = [v for k, v in attrs.items() if "completed" in k]
    assert n == len(rows) and n >= 20, (n, len(rows))
    assert done and not bool(done[0]), attrs
    print("interrupted run: %d samples in both files, completed = %s" % (n, done[0]))
PY
echo "ok: SIGTERM leaves readable files"

# 4. a scene with failure (the centrifuge case, coarse and short: two stages,
# weak enough to break): the stage table, the collapse pictures, /collapse
"$EXE" run "$SRC/cases/centrifuge-collapse.toml" --out "$TMP/d" --set lattice.D=2 \
  --set run.duration_s=14 --set materials.soil.cohesion_kPa=50 > "$TMP/d.log" 2>&1 \
  || { cat "$TMP/d.log"; fail "centrifuge run failed"; }
grep -q "static stage done" "$TMP/d.log" || { cat "$TMP/d.log"; fail "no static stage report"; }
grep -qE "^2 +200 " "$TMP/d.log" || { cat "$TMP/d.log"; fail "no stage table"; }
for f in collapse_stage_1.png collapse_stage_2.png collapse_final.png receivers.png; do
  [[ -s "$TMP/d/$f" ]] || fail "centrifuge: missing $f"
done
/usr/bin/python3 - "$TMP/d/result.h5" <<'PY' || fail "centrifuge result.h5"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    c = f["collapse"]
    assert list(c["stage"][()]) == [1, 2], c["stage"][()]
    assert np.allclose(c["t_end_s"][()], [7.0, 14.0]), c["t_end_s"][()]
    k = int(c["snapshot"][-1])
    b = f["snapshots/%06d/broken" % k][()]
    assert b.ndim == 2 and b.shape[1] == 2 and b.shape[0] == int(c["broken"][-1]), (b.shape, c["broken"][()])
    print("centrifuge: %d stages, %d broken bonds at the end, collapse stage %d"
          % (len(c["stage"]), b.shape[0], int(c.attrs["collapse_stage"])))
PY
echo "ok: a scene with failure writes its stage report and pictures"
