#!/usr/bin/env bash
# The mpsquake program's own options (CTest cli_options): --version; no
# arguments prints the help and runs nothing; `waves` still runs the wave
# check; --threads above the cores warns in one line, above 1024 is refused;
# MPSQUAKE_ISA caps --isa (a wider set asked for is refused, naming the cap).
#   test_cli_options.sh MPSQUAKE_EXE SOURCE_DIR
set -euo pipefail
EXE=$(realpath "$1")
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# a tiny run of the 1-D column (D = 4 m, 0.05 s): the options, not the physics
loud=(run "$SRC/cases/column-1d.toml" --set lattice.D=4 --set run.duration_s=0.05 --no-plots)
tiny=("${loud[@]}" --quiet)

# 1. --version: one line, the version and the revision, exit 0
rc=0; "$EXE" --version > "$TMP/v.log" 2>&1 || rc=$?
[[ $rc -eq 0 ]] || { cat "$TMP/v.log"; fail "--version: exit $rc"; }
grep -qE '^mpsquake [0-9]+\.[0-9]+\.[0-9]+ \(revision [^)]+\)$' "$TMP/v.log" \
  || fail "--version printed: $(cat "$TMP/v.log")"
echo "ok: --version: $(cat "$TMP/v.log")"

# 2. no arguments: the help (the subcommands listed), exit 0, nothing run
rc=0; (cd "$TMP" && "$EXE" > "$TMP/h.log" 2>&1) || rc=$?
[[ $rc -eq 0 ]] || { cat "$TMP/h.log"; fail "no arguments: exit $rc"; }
grep -q '^Usage:' "$TMP/h.log" || { cat "$TMP/h.log"; fail "no arguments: no usage line"; }
for sub in run waves info; do
  grep -qE "^ +$sub " "$TMP/h.log" || { cat "$TMP/h.log"; fail "no arguments: help does not list '$sub'"; }
done
grep -q 'mpsquake waves:' "$TMP/h.log" && fail "no arguments ran the wave check"
[[ -z $(ls -A "$TMP" | grep -v '\.log$') ]] || fail "no arguments wrote files: $(ls "$TMP")"
echo "ok: no arguments prints the help"

# 3. the wave check stays available as a subcommand
"$EXE" waves --ppw 10 > "$TMP/w.log" 2>&1 || true  # at 10 ppw the verdict is not asserted
grep -qE '^ +P +10 ' "$TMP/w.log" && grep -qE '^ +S +10 ' "$TMP/w.log" \
  || { cat "$TMP/w.log"; fail "mpsquake waves: no P and S rows"; }
echo "ok: mpsquake waves runs the wave check"

# 4. --threads above the cores: one warning line, the run goes on (exit 0);
# above 1024: refused before anything runs
cores=$("$EXE" info | sed -n 's/^threads: //p')
[[ $cores =~ ^[0-9]+$ ]] || fail "mpsquake info: no thread count"
over=$((cores + 3))
rc=0; "$EXE" "${tiny[@]}" --out "$TMP/t" --threads $over > "$TMP/t.log" 2>&1 || rc=$?
[[ $rc -eq 0 ]] || { cat "$TMP/t.log"; fail "--threads $over: exit $rc"; }
n=$(grep -c -- "--threads $over is more than the $cores cores" "$TMP/t.log" || true)
[[ $n -eq 1 ]] || { cat "$TMP/t.log"; fail "--threads $over on $cores cores: $n warning lines, expected 1"; }
[[ -s "$TMP/t/receivers.csv" ]] || fail "--threads $over: no results"
"$EXE" "${tiny[@]}" --out "$TMP/t1" --threads 1 > "$TMP/t1.log" 2>&1 || fail "--threads 1: exit $?"
grep -q 'more than' "$TMP/t1.log" && fail "--threads 1 warned: $(cat "$TMP/t1.log")"
if "$EXE" "${tiny[@]}" --out "$TMP/t2" --threads 100000 > "$TMP/t2.log" 2>&1; then
  fail "--threads 100000 accepted"
fi
grep -q -- '--threads' "$TMP/t2.log" || { cat "$TMP/t2.log"; fail "--threads 100000: message does not name --threads"; }
[[ ! -e "$TMP/t2" ]] || fail "--threads 100000: refused but wrote $TMP/t2"
echo "ok: --threads $over warns once; 100000 refused: $(head -1 "$TMP/t2.log")"

# 5. MPSQUAKE_ISA is a cap: a wider --isa is refused with the cap named, the
# capped set itself runs, and without --isa the cap is what runs
sets=$("$EXE" info | sed -n 's/^instruction sets: //p')
wide=""
for s in avx512 avx2; do [[ " $sets " == *" $s "* ]] && { wide=$s; break; }; done
if [[ -z $wide || " $sets " != *" sse2 "* ]]; then
  echo "skip: MPSQUAKE_ISA cap (this CPU or build has '$sets': no set wider than sse2)"
else
  if MPSQUAKE_ISA=sse2 "$EXE" "${tiny[@]}" --out "$TMP/i" --isa $wide > "$TMP/i.log" 2>&1; then
    fail "MPSQUAKE_ISA=sse2 --isa $wide accepted: $(cat "$TMP/i.log")"
  fi
  grep -q "'$wide' is above the cap MPSQUAKE_ISA=sse2" "$TMP/i.log" || { cat "$TMP/i.log"; fail "cap message"; }
  [[ $(wc -l < "$TMP/i.log") -eq 1 ]] || { cat "$TMP/i.log"; fail "cap refusal: more than one line"; }
  [[ ! -e "$TMP/i/receivers.csv" ]] || fail "cap refusal wrote results"
  for extra in "--isa sse2" ""; do
    # shellcheck disable=SC2086
    rc=0; MPSQUAKE_ISA=sse2 "$EXE" "${loud[@]}" --out "$TMP/j" $extra > "$TMP/j.log" 2>&1 || rc=$?
    [[ $rc -eq 0 ]] || { cat "$TMP/j.log"; fail "MPSQUAKE_ISA=sse2 $extra: exit $rc"; }
    grep -q 'sse2 kernels' "$TMP/j.log" || { cat "$TMP/j.log"; fail "MPSQUAKE_ISA=sse2 $extra: not the sse2 kernels"; }
    rm -rf "$TMP/j"
  done
  "$EXE" "${loud[@]}" --out "$TMP/k" --isa $wide > "$TMP/k.log" 2>&1 || fail "--isa $wide without a cap"
  grep -q "$wide kernels" "$TMP/k.log" || { cat "$TMP/k.log"; fail "--isa $wide: not the $wide kernels"; }
  echo "ok: MPSQUAKE_ISA=sse2 caps --isa $wide: $(cat "$TMP/i.log")"
fi
