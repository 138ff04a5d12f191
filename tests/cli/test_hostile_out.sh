#!/usr/bin/env bash
# Hostile cases of the result directory of `mpsquake run` (CTest cli_hostile_out;
# docs/result-files.md "One run per directory"). Each case asserts the exit
# code, the message and the state of the files afterwards: nothing that was
# complete before is lost, nothing incomplete looks complete.
#   test_hostile_out.sh MPSQUAKE_EXE SOURCE_DIR
# Small runs of the 1-D column at D = 4 m (about a second each).
set -euo pipefail
EXE=$1
SRC=$2
SCENE="$SRC/cases/column-1d.toml"
SMALL=(--set lattice.D=4 --set run.duration_s=1.0 --set output.snapshot_dt_s=0.25)
TMP=$(mktemp -d)
MNT=""
cleanup() {
  [[ -n $MNT ]] && umount "$MNT" 2>/dev/null || true
  rm -rf "$TMP"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
PY=/usr/bin/python3

# complete DIR SAMPLES SNAPSHOTS: the files of a finished run, final names only
complete() {
  local d=$1
  for f in receivers.csv result.h5; do [[ -s "$d/$f" ]] || fail "$d: no $f"; done
  for f in receivers.csv.part result.h5.part result.xmf.part result.xmf.tmp .mpsquake.lock; do
    [[ ! -e "$d/$f" ]] || fail "$d: $f left by a finished run"
  done
  $PY - "$d" "$2" "$3" <<'PY' || fail "$d: result.h5 of a finished run"
import os, sys, h5py
d, samples, snaps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rows = [l for l in open(os.path.join(d, "receivers.csv")) if l[0] != "t"]
with h5py.File(os.path.join(d, "result.h5"), "r") as f:
    n = f["receivers/t"].shape[0]
    assert int(f.attrs["completed"]) == 1, "completed"
    assert n == samples == len(rows), (n, samples, len(rows))
    assert int(f["snapshots"].attrs["count"]) == snaps, int(f["snapshots"].attrs["count"])
xmf = os.path.join(d, "result.xmf")
if snaps:
    t = open(xmf).read()
    assert "result.h5:/snapshots/%06d/ux" % (snaps - 1) in t and ".part" not in t, "result.xmf"
else:
    assert not os.path.exists(xmf), "result.xmf without snapshots"
PY
}

# partial DIR: a stopped run's files: .part names only, readable, completed = 0,
# the CSV at most one row ahead of result.h5 (a kill between the two)
partial() {
  local d=$1
  for f in receivers.csv result.h5 result.xmf receivers.png; do
    [[ ! -e "$d/$f" ]] || fail "$d: a stopped run has the complete name $f"
  done
  $PY - "$d" <<'PY' || fail "$d: partial files not readable"
import os, sys, h5py
d = sys.argv[1]
rows = [l for l in open(os.path.join(d, "receivers.csv.part")) if l[0] != "t"]
with h5py.File(os.path.join(d, "result.h5.part"), "r") as f:
    n = f["receivers/t"].shape[0]
    assert int(f.attrs["completed"]) == 0, "completed"
    assert n <= len(rows) <= n + 1, (n, len(rows))
    count = int(f["snapshots"].attrs["count"])
    for k in range(count):
        f["snapshots/%06d/ux" % k][()]
if count:
    t = open(os.path.join(d, "result.xmf.part")).read()
    assert "result.h5.part:/snapshots/000000/ux" in t, "result.xmf.part"
print("  partial: %d samples, %d snapshots" % (n, count))
PY
}

# refused LOG RC WHAT: exit 2 before any work, the message naming WHAT
refused() {
  local log=$1 rc=$2 what=$3
  [[ $rc -eq 2 ]] || { cat "$log"; fail "exit $rc, expected 2 ($what)"; }
  grep -q -- "$what" "$log" || { cat "$log"; fail "message does not say '$what'"; }
  ! grep -q "particles" "$log" || { cat "$log"; fail "refused after the lattice was built ($what)"; }
  echo "  refused: $(grep -m1 error "$log")"
}

hashes() { (cd "$1" && find . -type f ! -name .mpsquake.lock -print0 | sort -z | xargs -0 sha256sum); }

wait_samples() {  # DIR PID N: until DIR/receivers.csv.part has N rows
  for _ in $(seq 600); do
    [[ -s "$1/receivers.csv.part" ]] && (( $(wc -l < "$1/receivers.csv.part") > $3 )) && return 0
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}

# 1. a second run into the folder of a run still going, with and without
# HDF5's file locking: refused by the folder's lock before it opens anything;
# the first run's result.h5.part keeps growing and the run ends complete
echo "1. busy folder"
"$EXE" run "$SCENE" --out "$TMP/busy" --set lattice.D=4 --set run.duration_s=30 \
  --set output.snapshot_dt_s=1 --no-plots --quiet > "$TMP/busy.log" 2>&1 &
pid=$!
wait_samples "$TMP/busy" $pid 20 || { cat "$TMP/busy.log"; fail "first run did not start"; }
grep -q "pid $pid" "$TMP/busy/.mpsquake.lock" || fail "lock file does not name pid $pid"
for locking in default FALSE overwrite; do  # "overwrite": --overwrite does not break the lock either
  before=$(stat -c %s "$TMP/busy/result.h5.part")
  set +e
  if [[ $locking == FALSE ]]; then
    HDF5_USE_FILE_LOCKING=FALSE "$EXE" run "$SCENE" --out "$TMP/busy" "${SMALL[@]}" > "$TMP/b2.log" 2>&1
  elif [[ $locking == overwrite ]]; then
    HDF5_USE_FILE_LOCKING=FALSE "$EXE" run "$SCENE" --out "$TMP/busy" --overwrite "${SMALL[@]}" > "$TMP/b2.log" 2>&1
  else
    "$EXE" run "$SCENE" --out "$TMP/busy" "${SMALL[@]}" > "$TMP/b2.log" 2>&1
  fi
  rc=$?
  set -e
  refused "$TMP/b2.log" $rc "in use by another mpsquake run (pid $pid"
  (( $(stat -c %s "$TMP/busy/result.h5.part") >= before )) || fail "result.h5.part shrank (locking $locking)"
  # a reader without locking sees the state of some flush; one that lands
  # inside a flush may fail: retry (docs/result-files.md, reading while a run goes)
  opened=0
  for _ in 1 2 3 4 5 6 7 8; do
    if HDF5_USE_FILE_LOCKING=FALSE $PY -c "import h5py,sys; h5py.File(sys.argv[1],'r')['receivers/t'][()]" \
         "$TMP/busy/result.h5.part" 2>/dev/null; then opened=1; break; fi
    sleep 0.1
  done
  ((opened)) || fail "running job's result.h5.part does not open (after the refusal, locking $locking)"
  kill -0 $pid 2>/dev/null || fail "the first run ended before the second was tried: lengthen it"
done
set +e; wait $pid; rc=$?; set -e
[[ $rc -eq 0 ]] || { cat "$TMP/busy.log"; fail "first run: exit $rc"; }
complete "$TMP/busy" 6001 31
echo "ok: busy folder refused (HDF5 locking on and off, --overwrite), first run complete"

# 2. a rerun into a finished folder: refused without --overwrite, files untouched
echo "2. rerun into a finished folder"
hashes "$TMP/busy" > "$TMP/h.before"
set +e; "$EXE" run "$SCENE" --out "$TMP/busy" "${SMALL[@]}" > "$TMP/r.log" 2>&1; rc=$?; set -e
refused "$TMP/r.log" $rc "holds the results of an earlier run"
grep -q -- "--overwrite" "$TMP/r.log" || fail "the refusal does not name --overwrite"
hashes "$TMP/busy" > "$TMP/h.after"
cmp -s "$TMP/h.before" "$TMP/h.after" || fail "a refused rerun changed the old files"
echo "ok: rerun refused, old files untouched"

# 3. --overwrite: the old run's files that the new run does not write are gone
# (no stale result.xmf or plots); files that are not mpsquake's stay
echo "3. --overwrite"
"$EXE" run "$SCENE" --out "$TMP/ow" "${SMALL[@]}" > "$TMP/o1.log" 2>&1 || { cat "$TMP/o1.log"; fail "first run"; }
[[ -s "$TMP/ow/result.xmf" && -s "$TMP/ow/receivers.png" ]] || fail "first run: no result.xmf / receivers.png"
echo "mine" > "$TMP/ow/notes.txt"
"$EXE" run "$SCENE" --out "$TMP/ow" --overwrite --set lattice.D=4 --set run.duration_s=0.5 \
  --set output.snapshot_dt_s=0 --no-plots > "$TMP/o2.log" 2>&1 || { cat "$TMP/o2.log"; fail "--overwrite run"; }
complete "$TMP/ow" 101 0
[[ ! -e "$TMP/ow/receivers.png" ]] || fail "--overwrite: stale receivers.png"
[[ "$(cat "$TMP/ow/notes.txt")" == mine ]] || fail "--overwrite touched a file that is not mpsquake's"
echo "ok: --overwrite leaves no stale files: $(cd "$TMP/ow" && ls -A | tr '\n' ' ')"

# 4. bad --out and scene paths, refused before any work
echo "4. bad paths"
set +e; "$EXE" run "$SCENE" --out "" "${SMALL[@]}" > "$TMP/e.log" 2>&1; rc=$?; set -e
refused "$TMP/e.log" $rc "--out is empty"
set +e; "$EXE" run "$SRC/cases" --out "$TMP/d" "${SMALL[@]}" > "$TMP/e.log" 2>&1; rc=$?; set -e
refused "$TMP/e.log" $rc "$SRC/cases: is a directory"
[[ ! -e "$TMP/d" ]] || fail "a refused scene created the output directory"
echo "data" > "$TMP/file"
set +e; "$EXE" run "$SCENE" --out "$TMP/file" "${SMALL[@]}" > "$TMP/e.log" 2>&1; rc=$?; set -e
refused "$TMP/e.log" $rc "$TMP/file: exists and is not a directory"
[[ "$(cat "$TMP/file")" == data ]] || fail "--out FILE changed the file"
set +e; "$EXE" run "$SCENE" --out "$TMP/file/sub" "${SMALL[@]}" > "$TMP/e.log" 2>&1; rc=$?; set -e
refused "$TMP/e.log" $rc "cannot create the directory"
echo "ok: bad paths refused"

# 5. SIGTERM / SIGINT / SIGKILL at several moments: readable .part files marked
# incomplete; the next run is refused (an unfinished run's files), --overwrite
# takes the folder (a dead run's lock is free)
echo "5. signals"
n=0
for spec in "TERM 0" "TERM 5" "INT 40" "TERM+TERM 40" "KILL 40"; do
  read -r sig rows <<< "$spec"
  n=$((n + 1))
  d="$TMP/sig$n"
  "$EXE" run "$SCENE" --out "$d" --set lattice.D=4 --set run.duration_s=60 --set output.snapshot_dt_s=0.1 \
    --no-plots --quiet > "$TMP/s.log" 2>&1 &
  pid=$!
  if (( rows == 0 )); then  # during the setup, before the first sample
    for _ in $(seq 100); do [[ -e "$d/.mpsquake.lock" ]] && break; sleep 0.02; done
  else
    wait_samples "$d" $pid "$rows" || { cat "$TMP/s.log"; fail "$sig: run did not start"; }
  fi
  case $sig in
    TERM+TERM) kill -TERM $pid; kill -TERM $pid; want="130 143" ;;
    KILL) kill -KILL $pid; want=137 ;;
    *) kill -"$sig" $pid; want=130 ;;
  esac
  set +e; wait $pid; rc=$?; set -e
  [[ " $want " == *" $rc "* ]] || { cat "$TMP/s.log"; fail "$sig after $rows rows: exit $rc, expected $want"; }
  if [[ $rc -eq 130 ]]; then
    grep -q "partial results of the stopped run" "$TMP/s.log" || { cat "$TMP/s.log"; fail "$sig: no partial line"; }
  fi
  echo "  $sig after $rows rows: exit $rc"
  partial "$d"
  set +e; "$EXE" run "$SCENE" --out "$d" "${SMALL[@]}" > "$TMP/s2.log" 2>&1; rc=$?; set -e
  refused "$TMP/s2.log" $rc "an earlier run that did not finish"
  "$EXE" run "$SCENE" --out "$d" --overwrite "${SMALL[@]}" --no-plots > "$TMP/s3.log" 2>&1 ||
    { cat "$TMP/s3.log"; fail "$sig: --overwrite after a stopped run"; }
  complete "$d" 201 5
done
echo "ok: signals leave readable .part files, marked incomplete"

# 6. a full disk: one clear message naming the file and the cause, exit 2,
# no HDF5 error stack, no "infinite loop closing library"; the files stay .part.
# A read-only file system: refused before any work.
echo "6. full disk"
MNT="$TMP/small"
mkdir -p "$MNT"
if mount -t tmpfs -o size=300k tmpfs "$MNT" 2>/dev/null; then
  # the estimate (0.43 MB against 0.3 MB free) refuses it before any work,
  # naming the key that drives the size, and writes nothing
  set +e; "$EXE" run "$SCENE" --out "$MNT/e" "${SMALL[@]}" --quiet > "$TMP/e.log" 2>&1; rc=$?; set -e
  [[ $rc -eq 2 ]] || { cat "$TMP/e.log"; fail "full disk estimate: exit $rc, expected 2"; }
  grep -q "free where they go: use a larger output" "$TMP/e.log" || { cat "$TMP/e.log"; fail "full disk estimate: message"; }
  [[ $(wc -l < "$TMP/e.log") -eq 1 ]] || { cat "$TMP/e.log"; fail "full disk estimate: refused after work began"; }
  echo "  refused: $(cat "$TMP/e.log")"
  [[ ! -e "$MNT/e" ]] || fail "full disk: the refused run created its folder"
  # past the estimate (--no-limits) the disk fills while writing: one line
  set +e; "$EXE" run "$SCENE" --out "$MNT/r" "${SMALL[@]}" --quiet --no-limits > "$TMP/f.log" 2>"$TMP/f.err"; rc=$?; set -e
  [[ $rc -eq 2 ]] || { cat "$TMP/f.err"; fail "full disk: exit $rc, expected 2"; }
  [[ $(wc -l < "$TMP/f.err") -eq 1 ]] || { cat "$TMP/f.err"; fail "full disk: more than one line on stderr"; }
  grep -qE "^mpsquake: error: $MNT/r/(result.h5|receivers.csv|result.xmf)[a-z.]*: .*: No space left on device$" "$TMP/f.err" ||
    { cat "$TMP/f.err"; fail "full disk: message"; }
  [[ ! -e "$MNT/r/result.h5" ]] || fail "full disk: a result.h5 that looks complete"
  [[ -e "$MNT/r/result.h5.part" ]] || fail "full disk: no result.h5.part"
  echo "  $(cat "$TMP/f.err")"
  umount "$MNT"
  # a read-only file system: the directory itself, and one to create in it
  mount -t tmpfs -o ro,size=16k tmpfs "$MNT"
  set +e; "$EXE" run "$SCENE" --out "$MNT" "${SMALL[@]}" > "$TMP/f.log" 2>&1; rc=$?; set -e
  refused "$TMP/f.log" $rc "cannot create the lock file .mpsquake.lock (is the directory writable?): Read-only file system"
  set +e; "$EXE" run "$SCENE" --out "$MNT/sub" "${SMALL[@]}" > "$TMP/f.log" 2>&1; rc=$?; set -e
  refused "$TMP/f.log" $rc "cannot create the directory: Read-only file system"
  umount "$MNT"
  MNT=""
  echo "ok: full disk, read-only file system"
else
  echo "SKIP: full disk (cannot mount a small tmpfs here)"
fi
echo "all hostile result-directory cases passed"
