#!/usr/bin/env bash
# The Python package installed by `cmake --install --component python` into a
# prefix, moved, imports and runs from there (CTest python_install):
#   install_check.sh BUILD_DIR WORK_DIR PYTHON_INSTALL_DIR SOURCE_DIR
set -euo pipefail
build=$1 work=$2 rel=$3 src=$4
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --component python --prefix "$work/prefix" > "$work/install.log"
for f in __init__.py __init__.pyi py.typed; do
  [[ -s $work/prefix/$rel/mpsquake/$f || $f == py.typed ]] || { echo "FAIL: $rel/mpsquake/$f not installed"; exit 1; }
done
ls "$work/prefix/$rel/mpsquake/"_core*.so > /dev/null || { echo "FAIL: no _core module installed"; exit 1; }
mv "$work/prefix" "$work/moved"
cd "$work"
PYTHONPATH="$work/moved/$rel" /usr/bin/python3 - "$src/cases/column-1d.toml" "$work/moved/$rel" <<'PY'
import sys, mpsquake
assert mpsquake.__file__.startswith(sys.argv[2]), mpsquake.__file__
s = mpsquake.Simulation(sys.argv[1], threads=1, overrides={"lattice.D": 4, "run.duration_s": 0.05})
s.run()
assert s.completed and s.ux.size > 0
print("ok: installed into", sys.argv[2], "and moved; imported and ran", s.steps, "steps")
PY
