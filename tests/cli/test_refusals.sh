#!/usr/bin/env bash
# Refusals before work (CTest cli_refusals): absurd sizes, a receiver deep in
# the body, a malformed accelerogram header are refused in well under a
# second, with the key that drives them and no result folder written; a
# SIGTERM during the static stage under gravity stops the run there.
#   test_refusals.sh MPSQUAKE_EXE SOURCE_DIR
set -euo pipefail
EXE=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# refused NAME EXPECTED_TEXT SCENE [--set ...]: exit 2 within 2 s, the text
# in the message, nothing written, a small peak memory
refused() {
  local name=$1 text=$2 scene=$3
  shift 3
  local t0=$(date +%s.%N)
  local rc=0
  /usr/bin/time -f "%M" -o "$TMP/$name.rss" "$EXE" run "$scene" --out "$TMP/$name" --no-plots "$@" \
    > "$TMP/$name.log" 2>&1 || rc=$?
  local t1=$(date +%s.%N)
  [[ $rc -eq 2 ]] || { cat "$TMP/$name.log"; fail "$name: exit $rc, expected 2"; }
  grep -qF -- "$text" "$TMP/$name.log" || { cat "$TMP/$name.log"; fail "$name: message lacks '$text'"; }
  awk -v a="$t0" -v b="$t1" 'BEGIN { exit !(b - a < 2.0) }' || fail "$name: took $(awk -v a="$t0" -v b="$t1" 'BEGIN{print b-a}') s"
  local rss=$(tail -1 "$TMP/$name.rss")
  [[ $rss -lt 200000 ]] || fail "$name: peak memory $rss kB before refusing"
  [[ ! -e "$TMP/$name/result.h5" && ! -e "$TMP/$name/receivers.csv" ]] || fail "$name: wrote results"
  echo "ok: $name refused ($(head -c 160 "$TMP/$name.log" | tr '\n' ' '))"
}

WS=$SRC/cases/wave-slope.toml
refused duration "run.duration_s" "$WS" --set run.duration_s=1e9
refused duration_overflow "run.duration_s" "$WS" --set run.duration_s=1e300
refused sample_dt "output.sample_dt_s" "$WS" --set output.sample_dt_s=1e-9
refused snapshot_dt "output.snapshot_dt_s: expected a snapshot interval at least output.sample_dt_s" \
  "$WS" --set output.snapshot_dt_s=1e-5
refused tiny_D "lattice.D" "$WS" --set lattice.D=0.1
grep -q "GB of memory" "$TMP/tiny_D.log" || fail "tiny_D: no memory estimate in the message"
refused deep_receiver "receivers[0].x: expected a receiver on the surface" "$WS" \
  --set receivers.0.x=60 --set receivers.0.y=20

# a refusal costs an earlier run nothing, even with --overwrite (the
# estimate is checked before the folder is taken)
"$EXE" run "$SRC/cases/wave-slope.toml" --out "$TMP/done" --set lattice.D=8 --set run.duration_s=0.5 \
  --no-plots > "$TMP/done.log" 2>&1 || { cat "$TMP/done.log"; fail "a small run failed"; }
before=$(cd "$TMP/done" && md5sum receivers.csv result.h5 result.xmf)
rc=0
"$EXE" run "$SRC/cases/wave-slope.toml" --out "$TMP/done" --overwrite --set run.duration_s=1e9 \
  --no-plots > "$TMP/done2.log" 2>&1 || rc=$?
[[ $rc -eq 2 ]] || { cat "$TMP/done2.log"; fail "--overwrite with 1e9 s: exit $rc, expected 2"; }
grep -q "run.duration_s" "$TMP/done2.log" || { cat "$TMP/done2.log"; fail "--overwrite refusal lacks the key"; }
after=$(cd "$TMP/done" && md5sum receivers.csv result.h5 result.xmf)
[[ "$before" == "$after" ]] || fail "a refused --overwrite run changed the earlier results"
echo "ok: a refused --overwrite run left the earlier results as they were"

# --no-limits runs what the estimate refuses (stopped here after it has started)
rc=0
timeout -s TERM 4 "$EXE" run "$WS" --out "$TMP/nolimits" --no-limits --no-plots --set lattice.D=8 \
  --set run.duration_s=1e9 > "$TMP/nolimits.log" 2>&1 || rc=$?
[[ $rc -ne 2 ]] || { cat "$TMP/nolimits.log"; fail "--no-limits: still refused"; }
grep -q "estimate:" "$TMP/nolimits.log" || { cat "$TMP/nolimits.log"; fail "--no-limits: no estimate printed"; }
echo "ok: --no-limits starts the run (exit $rc after the timeout)"

# an AT2 header asking for 1e12 values is refused at its line 4
mkdir -p "$TMP/rec"
printf 'PEER NGA STRONG MOTION DATABASE RECORD\nTEST\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS= 1000000000000, DT= .0050 SEC\n 0.1 0.2 0.3\n' \
  > "$TMP/rec/big.at2"
refused at2_npts "big.at2:4" "$SRC/cases/column-1d.toml" \
  --set 'input.x={kind="file", path="'"$TMP/rec/big.at2"'"}'
grep -q "NPTS" "$TMP/at2_npts.log" || fail "at2_npts: message does not name NPTS"

# SIGTERM during the static stage under gravity: the run stops there, exit 130
CC=$SRC/cases/centrifuge-collapse.toml
"$EXE" run "$CC" --out "$TMP/static" --no-plots --set lattice.D=0.5 --set gravity.static_tolerance=1e-12 \
  > "$TMP/static.log" 2>&1 &
pid=$!
for _ in $(seq 1 200); do
  grep -q "static stage: t =" "$TMP/static.log" 2>/dev/null && break
  grep -q "^  estimate:" "$TMP/static.log" 2>/dev/null && sleep 1 && break
  sleep 0.1
done
kill -TERM $pid
t0=$(date +%s)
rc=0
wait $pid || rc=$?
t1=$(date +%s)
[[ $rc -eq 130 || $rc -eq 143 ]] || { cat "$TMP/static.log"; fail "static stage: exit $rc after SIGTERM"; }
(( t1 - t0 <= 5 )) || fail "static stage: took $((t1 - t0)) s to stop"
grep -q "static stage stopped" "$TMP/static.log" || { cat "$TMP/static.log"; fail "static stage: not reported as stopped"; }
echo "ok: SIGTERM in the static stage stopped it (exit $rc)"
