#!/bin/bash
# tests/failure/test_plot_collapse.sh SOURCE_DIR: scripts/plot_collapse.py on
# a small synthetic result.h5 (written here with h5py): a slope on a rigid
# table in a container, the static state at t = 0 and two stage ends in which
# a block slides 3 m down a line, broken bond pairs across that line, a
# /collapse stage report. Checks that the PNGs of --all-stages and --snapshot
# exist, are PNGs and are not empty; that a file without /collapse, without
# broken bonds and without the static state still draws (and says what it
# colours by); that bad input is refused with a message; and, on the figures
# themselves (the script imported, its figures kept): every broken bond is
# marked at the midpoint of its particles' reference positions (not of the
# moved ones, 3 m away), the colour is |u - u_static| (the settlement under
# gravity left out), every picture of one call has the same colour limits
# and axes, and the table particles are not coloured.
set -euo pipefail
src=${1:?usage: test_plot_collapse.sh SOURCE_DIR}
py=/usr/bin/python3
script="$src/scripts/plot_collapse.py"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mpsquake-plot-collapse.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

"$py" - "$tmp" <<'PY'
import sys
import h5py
import numpy as np

tmp = sys.argv[1]
D = 0.5
# a small slope: 12 x 6 lattice, the top-right corner cut off, on two rows of
# table particles (material 1, after the scene's one material) reaching past
# the walls at x = 0 and x = 6
pts = [(D / 2 + i * D, D / 2 + j * D) for j in range(6) for i in range(12) if i + j < 13]
table = [(D / 2 + i * D, -D / 2 - j * D) for j in range(2) for i in range(-2, 14)]
x0 = np.array([p[0] for p in pts + table])
y0 = np.array([p[1] for p in pts + table])
n, nb = x0.size, len(pts)
material = np.array([0] * nb + [1] * len(table), dtype=np.int32)
body = material == 0
SCENE = """name = "synthetic"
[geometry]
domain = [[0, 0], [6, 0], [6, 0.5], [0.5, 6], [0, 6]]
[[materials]]
name = "soil"
[container]
enabled = true
[gravity]
g_m_s2 = 9.81
"""
settle = np.where(body, -0.01 * y0, 0.0)  # the settlement under gravity: static, not coloured
SLIDE = 3.0  # m per stage: far more than D, so moved midpoints are far from the reference ones


def write(path, report=True, broken=True, static=True):
    with h5py.File(path, "w") as f:
        f.attrs["D"] = D
        f.attrs["scene_name"] = "synthetic"
        f.attrs["scene_text"] = SCENE
        f.attrs["overrides"] = ""
        f["particles/x0"] = x0
        f["particles/y0"] = y0
        f["particles/id"] = np.arange(n, dtype=np.int32)
        f["particles/material"] = material
        s = f.create_group("snapshots")
        times = (0.0, 7.0, 14.0) if static else (7.0, 14.0)
        for k, t in enumerate(times):
            g = s.create_group(f"{k:06d}")
            g["t"] = t
            stage = int(round(t / 7))
            # a block sliding down along the line x + y = 3.5
            slide = body * (x0 + y0 > 3.5) * SLIDE * stage
            g["ux"] = (slide * np.cos(np.pi / 4)).astype(np.float32)
            g["uy"] = (settle - slide * np.sin(np.pi / 4)).astype(np.float32)
            if broken and stage:
                pairs = [(a, b) for a in range(nb) for b in range(a + 1, nb)
                         if abs(x0[a] - x0[b]) + abs(y0[a] - y0[b]) < 1.01 * D
                         and (x0[a] + y0[a] > 3.5) != (x0[b] + y0[b] > 3.5)]
                g["broken"] = np.array(pairs[: 4 * stage], dtype=np.int32).reshape(-1, 2)
            elif k == 1:
                g["broken"] = np.zeros((0, 2), dtype=np.int32)  # empty
        s.attrs["count"] = np.int64(len(times))
        if report:
            c = f.create_group("collapse")
            c["stage"] = np.array([1, 2], dtype=np.int32)
            c["amplitude_m_s2"] = np.array([1.0, 2.0])
            c["t_end_s"] = np.array([7.0, 14.0])
            c["slope_top_ux_m"] = np.array([1.0, 2.0]) * SLIDE * np.cos(np.pi / 4)
            c["slipping"] = np.array([10, 25], dtype=np.int64)
            c["broken"] = np.array([4, 8], dtype=np.int64)
            c["snapshot"] = np.array([1, 2], dtype=np.int32)


import os
os.makedirs(f"{tmp}/run", exist_ok=True)
os.makedirs(f"{tmp}/plain", exist_ok=True)
write(f"{tmp}/run/result.h5")
write(f"{tmp}/plain/result.h5", report=False, broken=False, static=False)
with h5py.File(f"{tmp}/bad.h5", "w") as f:
    f["particles/x0"] = x0
    f["particles/y0"] = y0
    g = f.create_group("snapshots/000000")
    g["ux"] = np.zeros(n, np.float32)
    g["uy"] = np.zeros(n, np.float32)
    g["broken"] = np.array([[0, n]], dtype=np.int32)  # out of range
PY

is_png() {  # a non-empty PNG file
  [[ -s "$1" ]] || { echo "FAIL: $1 missing or empty"; return 1; }
  [[ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" == "89504e470d0a1a0a" ]] ||
    { echo "FAIL: $1 is not a PNG"; return 1; }
  [[ $(stat -c %s "$1") -gt 5000 ]] || { echo "FAIL: $1 is suspiciously small"; return 1; }
}

fail=0
"$py" "$script" "$tmp/run" --all-stages --out "$tmp/png" > "$tmp/out.txt"
for f in collapse_stage_1.png collapse_stage_2.png collapse_final.png; do
  is_png "$tmp/png/$f" || fail=1
  grep -q "$tmp/png/$f" "$tmp/out.txt" || { echo "FAIL: $f not printed"; fail=1; }
done

# --snapshot into the run directory (the default --out), the result file given directly
"$py" "$script" "$tmp/run/result.h5" --snapshot 0 -1 > /dev/null
is_png "$tmp/run/snapshot_0.png" || fail=1
is_png "$tmp/run/snapshot_2.png" || fail=1
[[ ! -e "$tmp/run/collapse_final.png" ]] || { echo "FAIL: --snapshot alone drew the final"; fail=1; }

# no /collapse, no broken bonds, no static state: --all-stages warns and draws the final only
"$py" "$script" "$tmp/plain" --all-stages 2> "$tmp/err.txt" > /dev/null
is_png "$tmp/plain/collapse_final.png" || fail=1
grep -q "no stage report" "$tmp/err.txt" || { echo "FAIL: no warning without /collapse"; fail=1; }
grep -q "no snapshot at t = 0 (the static state under gravity): colouring by |u|" "$tmp/err.txt" ||
  { echo "FAIL: no note without the static state: $(cat "$tmp/err.txt")"; fail=1; }
ls "$tmp/plain"/collapse_stage_*.png > /dev/null 2>&1 && { echo "FAIL: stage PNGs without a report"; fail=1; }

# bad input: refused with a message naming the dataset
if "$py" "$script" "$tmp/bad.h5" 2> "$tmp/err.txt" > /dev/null; then
  echo "FAIL: out-of-range broken pair accepted"; fail=1
fi
grep -q "/snapshots/000000/broken: expected indices" "$tmp/err.txt" ||
  { echo "FAIL: message: $(cat "$tmp/err.txt")"; fail=1; }
if "$py" "$script" "$tmp/run" --snapshot 5 2> "$tmp/err.txt" > /dev/null; then
  echo "FAIL: --snapshot 5 of 2 accepted"; fail=1
fi
grep -q "expected -3 <= K < 3" "$tmp/err.txt" || { echo "FAIL: message: $(cat "$tmp/err.txt")"; fail=1; }

# what the figures hold: the script imported, its figures kept instead of closed
"$py" - "$tmp" "$script" > "$tmp/figs.txt" 2>&1 <<'PY' || { echo "FAIL: figure checks:"; cat "$tmp/figs.txt"; fail=1; }
import importlib.util
import sys

import h5py
import numpy as np
from matplotlib.collections import EllipseCollection, PathCollection
from matplotlib.figure import Figure

tmp, script = sys.argv[1], sys.argv[2]
SLIDE = 3.0  # as written above
spec = importlib.util.spec_from_file_location("plot_collapse", script)
pc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pc)
figs = []
pc.plt.close = lambda fig=None: figs.append(fig) if isinstance(fig, Figure) else None  # keep them

f = h5py.File(f"{tmp}/run/result.h5", "r")
x0, y0 = f["particles/x0"][()], f["particles/y0"][()]
body = f["particles/material"][()] == 0
snap = {k: f[f"snapshots/{k:06d}"] for k in range(3)}
u = {k: (snap[k]["ux"][()].astype(float), snap[k]["uy"][()].astype(float)) for k in range(3)}
errors = []


def check(ok, what):
    if not ok:
        errors.append(what)


def coloured(fig):  # the deformed panel's coloured discs
    (c,) = [c for c in fig.axes[0].collections if isinstance(c, EllipseCollection)
            and c.get_array() is not None]
    return c


def marks(fig):  # the broken-bond marks of the reference panel
    pts = [c.get_offsets() for c in fig.axes[1].collections if isinstance(c, PathCollection)]
    return np.concatenate(pts) if pts else np.zeros((0, 2))


for scale in ("linear", "log"):
    figs.clear()
    sys.argv = [script, f"{tmp}/run", "--all-stages", "--snapshot", "0", "--colour-scale", scale,
                "--out", f"{tmp}/figs-{scale}"]
    pc.main()
    # snapshot_0, collapse_stage_1, collapse_stage_2, collapse_final
    check(len(figs) == 4, f"{scale}: {len(figs)} figures, expected 4")
    shown = [1, 2]  # the stage pictures' snapshots
    for fig, k in zip(figs[1:3], shown):
        b = snap[k]["broken"][()]
        ref = np.column_stack([(x0[b[:, 0]] + x0[b[:, 1]]) / 2, (y0[b[:, 0]] + y0[b[:, 1]]) / 2])
        got = marks(fig)
        key = lambda a: np.round(a, 9)[np.lexsort(np.round(a, 9).T[::-1])]
        check(got.shape == ref.shape and np.allclose(key(got), key(ref)),
              f"{scale}: snapshot {k}: broken bonds not marked at the reference midpoints: "
              f"{got.tolist()} against {ref.tolist()}")
        moved = ref + np.array([SLIDE * k * np.cos(np.pi / 4) / 2, -SLIDE * k * np.sin(np.pi / 4) / 2])
        check(not np.any(np.all(np.isclose(got[:, None, :], moved[None, :, :]), axis=2)),
              f"{scale}: snapshot {k}: a mark at a moved midpoint")
        c = coloured(fig)
        check(len(c.get_array()) == int(body.sum()), f"{scale}: the table particles are coloured")
        if scale == "linear":
            want = np.hypot(u[k][0] - u[0][0], u[k][1] - u[0][1])[body]
            check(np.allclose(np.asarray(c.get_array()), want, atol=1e-6),
                  f"{scale}: snapshot {k}: colour is not |u - u_static|")
            check(not np.allclose(want, np.hypot(*u[k])[body]), "test: settlement too small")
    # the static state itself: no displacement since it
    if scale == "linear":
        check(np.allclose(np.asarray(coloured(figs[0]).get_array()), 0, atol=1e-7),
              "snapshot 0 (the static state) not coloured 0")
    norms = {(coloured(g).norm.vmin, coloured(g).norm.vmax) for g in figs}
    check(len(norms) == 1, f"{scale}: colour limits differ between the pictures: {norms}")
    vmax = max(np.hypot(u[k][0] - u[0][0], u[k][1] - u[0][1])[body].max() for k in range(3))
    check(np.isclose(next(iter(norms))[1], vmax, rtol=1e-6),
          f"{scale}: colour maximum {norms} is not the largest displacement {vmax}")
    lims = {(g.axes[0].get_xlim(), g.axes[0].get_ylim(), g.axes[1].get_ylim()) for g in figs}
    check(len(lims) == 1, f"{scale}: axes differ between the pictures: {lims}")
    # stage 2: the 4 bonds of stage 1 black, the 4 new ones red
    colours = [tuple(np.round(c.get_facecolor()[0], 3)) for c in figs[2].axes[1].collections
               if isinstance(c, PathCollection)]
    check(len(colours) == 2 and colours[0] != colours[1], f"{scale}: stage 2 does not tell new "
          f"bonds from earlier ones: {colours}")

if errors:
    print("\n".join(errors))
    sys.exit(1)
print("figure checks passed")
PY

[[ $fail == 0 ]] && echo "plot_collapse: all checks passed"
exit $fail
