#!/usr/bin/env bash
# The installed package can be moved (CTest package_relocate):
#  1. install into WORK_DIR/prefix; no installed file may name the prefix,
#     the build tree or the sources, and the package's CMake files may hold
#     no absolute path at all (a dependency is found again on the consumer's
#     machine, not baked in);
#  2. move the prefix to another folder (another depth too);
#  3. build tests/package/consumer (the kernels, and the simulation layer with
#     its HDF5 and toml++ links; C++ only, and with C enabled) against the
#     moved prefix and run them; and tests/package/consumer/consumer_c.c, the
#     C API built with nothing but `pkg-config --cflags --libs mpsquake`;
#  4. run the moved `mpsquake`, called through PATH from another folder, on a
#     small scene: it finds its plot scripts and writes receivers.png (that
#     check is skipped, saying why, if /usr/bin/python3 has no matplotlib).
#   relocate.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$(realpath "$1") src=$(realpath "$2") work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
work=$(realpath "$work")
prefix=$work/prefix

# 1. install; nothing absolute in it
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
[[ -x $prefix/bin/mpsquake ]] || fail "no bin/mpsquake installed"
for s in plot_receivers.py plot_collapse.py; do
  [[ -s $prefix/share/mpsquake/scripts/$s ]] || fail "share/mpsquake/scripts/$s not installed"
done
for p in "$prefix" "$build" "$src"; do
  if grep -rlF -- "$p" "$prefix" > "$work/hits.txt"; then
    fail "installed files name $p: $(tr '\n' ' ' < "$work/hits.txt")"
  fi
done
# a quoted or listed absolute path (/usr/lib/..., C:/...) in the package's CMake files
if grep -nE '(^|[";(: ])(/|[A-Za-z]:/)[A-Za-z0-9_]' "$prefix"/lib*/cmake/mpsquake/*.cmake > "$work/abs.txt"; then
  fail "absolute paths in the installed CMake package: $(cat "$work/abs.txt")"
fi
echo "ok: installed $(find "$prefix" -type f | wc -l) files; none names the prefix, the build or the sources"

# 2. move it
moved=$work/moved/to/another/place
mkdir -p "$(dirname "$moved")"
mv "$prefix" "$moved"
[[ ! -e $prefix ]] || fail "the old prefix is still there"

# 3. consumers against the moved prefix
cmake -S "$src/tests/package/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
      -DUSE_FIND_PACKAGE=ON -DUSE_SIM=ON -DCMAKE_PREFIX_PATH="$moved" > "$work/configure.log" 2>&1 \
  || { cat "$work/configure.log"; fail "configuring the consumer against the moved prefix"; }
grep -qF "mpsquake_DIR:PATH=$moved/" "$work/build/CMakeCache.txt" \
  || fail "the consumer did not find the moved package: $(grep mpsquake_DIR "$work/build/CMakeCache.txt")"
cmake --build "$work/build" -j2 > "$work/build.log" 2>&1 || { tail -30 "$work/build.log"; fail "building the consumer"; }
"$work/build/consumer"
(cd "$work" && "$work/build/consumer_sim" "$src/cases/column-1d.toml" "$work/sim-out")
# the same with C enabled: the package finds HDF5 through FindHDF5 then
cmake -S "$src/tests/package/consumer" -B "$work/build-c" -DCMAKE_BUILD_TYPE=Release -DENABLE_C=ON \
      -DUSE_FIND_PACKAGE=ON -DUSE_SIM=ON -DCMAKE_PREFIX_PATH="$moved" > "$work/configure-c.log" 2>&1 \
  || { cat "$work/configure-c.log"; fail "configuring the consumer with C enabled"; }
cmake --build "$work/build-c" -j2 --target consumer_sim consumer_capi > "$work/build-c.log" 2>&1 \
  || { tail -30 "$work/build-c.log"; fail "building the consumer with C enabled"; }
(cd "$work" && "$work/build-c/consumer_sim" "$src/cases/column-1d.toml" "$work/sim-out-c")
"$work/build-c/consumer_capi" || fail "the C consumer (mpsquake::capi) failed"  # its RUNPATH finds libmpsquake.so.1
# the C API through pkg-config alone (mpsquake.pc, relative to its folder)
pc=$(find "$moved" -name mpsquake.pc -path '*/pkgconfig/*' | head -1)
[[ -n $pc ]] || fail "no mpsquake.pc installed"
so=$(find "$moved" -name 'libmpsquake.so.1' | head -1)
[[ -n $so ]] || fail "no libmpsquake.so.1 installed"
if command -v pkg-config > /dev/null && command -v cc > /dev/null; then
  pcdir=$(dirname "$pc")
  flags=$(PKG_CONFIG_PATH=$pcdir pkg-config --cflags --libs mpsquake) || fail "pkg-config mpsquake"
  [[ $flags == *"$moved/"* ]] || fail "pkg-config gives no path in the moved prefix: $flags"
  # shellcheck disable=SC2086
  cc -std=c11 -Wall -Wextra -o "$work/consumer_c" "$src/tests/package/consumer/consumer_c.c" $flags \
    > "$work/build-pc.log" 2>&1 || { cat "$work/build-pc.log"; fail "building the C consumer with pkg-config"; }
  LD_LIBRARY_PATH=$(dirname "$so") "$work/consumer_c" || fail "the C consumer (pkg-config) failed"
else
  echo "skip: the pkg-config C consumer: no pkg-config or cc (scripts/deps.sh installs pkg-config)"
fi
echo "ok: consumers built and run against the moved prefix"

# 4. the moved program, through PATH, from another folder
mkdir -p "$work/elsewhere"
(cd "$work/elsewhere" && PATH="$moved/bin:$PATH" mpsquake run "$src/cases/column-1d.toml" --out run \
   --set lattice.D=4 --set run.duration_s=0.5 --quiet > "$work/run.log" 2>&1) \
  || { cat "$work/run.log"; fail "the moved mpsquake failed"; }
[[ -s $work/elsewhere/run/receivers.csv ]] || fail "the moved mpsquake wrote no receivers.csv"
grep -q "no plots" "$work/run.log" && { cat "$work/run.log"; fail "the moved mpsquake did not find its plot scripts"; }
if /usr/bin/python3 -c 'import matplotlib' 2> /dev/null; then
  [[ -s $work/elsewhere/run/receivers.png ]] || { cat "$work/run.log"; fail "the moved mpsquake wrote no receivers.png"; }
  echo "ok: the moved mpsquake ran and plotted ($work/elsewhere/run/receivers.png)"
else
  echo "skip: receivers.png not checked: /usr/bin/python3 has no matplotlib (the scripts were found)"
fi
