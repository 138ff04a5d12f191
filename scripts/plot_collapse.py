#!/usr/bin/python3
"""Draw the slope of a collapse run (DIR/result.h5) as PNG: deformed shape and failure line.

    scripts/plot_collapse.py RESULT_DIR [--snapshot K ...] [--all-stages] [--out DIR]
                             [--colour-scale log|linear]

Each picture has two panels on the same axes (one above the other; side by
side for a section taller than wide):

  deformed  the particles at their deformed positions x0 + ux, y0 + uy
            (/particles/x0, y0; /snapshots/NNNNNN/ux, uy: relative to the
            table), coloured by the displacement since the static state
            under gravity, |u - u_static| (u_static: the snapshot at t = 0,
            which the run writes at the end of the static stage; the time of
            a run with gravity starts there). This is the displacement the
            stage report names (/collapse slope_top_ux_m, slope_top_uy_m are
            the same difference at the collapse receiver). A file without a
            snapshot at t = 0 (no periodic snapshots, or a run restored part
            way) has no static state to subtract: the colour is then |u|,
            settlement included, the colour bar says so and a note is printed
            (a scene without gravity: |u|, no note). The reference outline
            (geometry.domain) is drawn dashed.
  reference the particles at their reference positions x0, y0 (grey) with
            the broken bonds of that snapshot (/snapshots/NNNNNN/broken: int32
            [k][2] pairs of indices into the /particles order; absent or
            empty when none) marked at the midpoints of their two particles'
            reference positions: the failure line on the undeformed section,
            where a geotechnical engineer draws it. Bonds broken since the
            previous stage end are red, those broken before it black.

Both panels mark the container: its rigid table particles (the two rows
below the domain; the material index after the scene's materials) dark grey,
the side walls as grey bars. In the deformed panel the wall is black where a
particle touches it (centre within D/2 of it, the contact test of
kernels/walls.cpp). A wall pushes and never pulls: the line at the bottom
gives, for each side wall, the largest gap between it and the column of
particles beside it in the snapshots up to this one (a snapshot every
output.snapshot_dt_s: a lower bound). The bands of broken bonds that start
at the back wall of the centrifuge case form while the soil is off that wall
(docs/result-files.md, "The bands along the container walls").

One colour scale for all the pictures of one call (the stages, the final
and --snapshot pictures alike), logarithmic by default over five decades
below the largest displacement drawn, so stages of millimetres and a
collapse of metres can be compared; the axes are the same in every picture.
Equal axis aspect; particles as discs of diameter D (the root attribute D,
else the smallest spacing of x0).

  --snapshot K ...  snapshot_<K>.png for each K (0-based; negative counts
                    from the end: -1 is the last complete snapshot)
  --all-stages      collapse_stage_<k>.png for every row of the stage report
                    (group /collapse: 1-D datasets stage (i4), amplitude_m_s2,
                    t_end_s, slope_top_ux_m (permanent displacement relative
                    to the table and the static state), slipping (i8), broken
                    (i8), snapshot (i4: the snapshot written at that stage
                    end)), titled with the stage, its amplitude (gal) and the
                    displacement, plus collapse_final.png (the last snapshot)
  (neither)         collapse_final.png only
  --out DIR         where the PNGs go (default: RESULT_DIR)
  --colour-scale S  log (default) or linear (0 to the largest displacement)

RESULT_DIR may also be the result.h5 file itself. A run stopped part way
draws what it wrote (the /snapshots attribute `count` is the number of
complete snapshots; a stage whose snapshot is not there is skipped with a
message). Needs the Debian numpy, matplotlib and h5py (/usr/bin/python3);
draws with the Agg backend, no display needed. Prints the path of every PNG
it writes.
"""
import argparse
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402
from matplotlib.colors import LogNorm, Normalize  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

REPORT_FIELDS = ("stage", "amplitude_m_s2", "t_end_s", "slope_top_ux_m", "slipping", "broken",
                 "snapshot")
LOG_DECADES = 5  # the log colour scale spans vmax / 10^5 .. vmax
NEW_COLOUR = "#d62728"  # bonds broken since the previous stage end
OLD_COLOUR = "black"


def fail(msg):
    sys.exit(f"plot_collapse.py: {msg}")


def note(msg):
    print(f"plot_collapse.py: {msg}", file=sys.stderr)


def snapshot_names(f, path):
    """Names of the complete snapshots, in time order."""
    if "snapshots" not in f:
        return []
    g = f["snapshots"]
    names = sorted(k for k in g.keys() if k.isdigit())
    if "count" in g.attrs:
        names = names[: int(g.attrs["count"])]
    return names


def spacing(f, x0, y0):
    if "D" in f.attrs and float(f.attrs["D"]) > 0:
        return float(f.attrs["D"])
    pts = np.unique(np.concatenate([np.diff(np.unique(x0)), np.diff(np.unique(y0))]))
    pts = pts[pts > 1e-12 * max(1.0, float(np.max(np.abs(np.concatenate([x0, y0])))))]
    return float(pts.min()) if pts.size else 1.0


def read_report(f, path):
    """The stage report as a dict of arrays, or None without /collapse."""
    if "collapse" not in f:
        return None
    g = f["collapse"]
    missing = [k for k in REPORT_FIELDS if k not in g]
    if missing:
        fail(f"{path}:/collapse: expected the datasets {', '.join(REPORT_FIELDS)}; "
             f"missing {', '.join(missing)}")
    rep = {k: np.asarray(g[k][()]).reshape(-1) for k in REPORT_FIELDS}
    n = min(len(v) for v in rep.values())  # a run stopped while writing a row
    return {k: v[:n] for k, v in rep.items()}


def attr_text(f, name):
    v = f.attrs.get(name, "")
    return v.decode() if isinstance(v, bytes) else str(v)


def scene_of(f):
    """The scene as read (root attribute scene_text) with the --set overrides
    (attribute overrides, key=value lines) applied as far as plain keys go;
    {} when there is none or it does not parse."""
    try:
        sc = tomllib.loads(attr_text(f, "scene_text"))
    except (tomllib.TOMLDecodeError, ValueError):
        return {}
    for line in attr_text(f, "overrides").splitlines():
        key, eq, value = line.partition("=")
        if not eq:
            continue
        try:
            v = tomllib.loads(f"v = {value.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            continue
        node, parts = sc, key.strip().split(".")
        for p in parts[:-1]:
            node = node.get(p) if isinstance(node, dict) else None
            if not isinstance(node, dict):
                break
        else:
            node[parts[-1]] = v
    return sc


class result:
    def __init__(self, path):
        self.path = path
        try:
            self.f = h5py.File(path, "r")
        except OSError as e:
            fail(f"{path}: cannot open as HDF5 ({e})")
        f = self.f
        for k in ("particles/x0", "particles/y0"):
            if k not in f:
                fail(f"{path}: expected the dataset /{k} (docs/result-files.md)")
        self.x0 = f["particles/x0"][()].astype(float)
        self.y0 = f["particles/y0"][()].astype(float)
        self.n = self.x0.size
        self.names = snapshot_names(f, path)
        self.D = spacing(f, self.x0, self.y0)
        self.report = read_report(f, path)
        sc = scene_of(f)
        # the container: its rigid table particles carry the material index
        # after the scene's materials (sim/scene_body.cpp), its walls stand at
        # the domain's x extent (sim/simulation.cpp)
        self.table = np.zeros(self.n, dtype=bool)
        self.walls = []
        self.outline = None
        dom = sc.get("geometry", {}).get("domain") if isinstance(sc.get("geometry"), dict) else None
        if isinstance(dom, list) and len(dom) >= 3:
            try:
                self.outline = np.array(dom, dtype=float).reshape(-1, 2)
            except (TypeError, ValueError):
                self.outline = None
        cont = sc.get("container", {})
        if isinstance(cont, dict) and cont.get("enabled") is True:
            mats = sc.get("materials", [])
            if "particles/material" in f and isinstance(mats, list):
                self.table = f["particles/material"][()] == len(mats)
            body = ~self.table
            if self.outline is not None:
                self.walls = [float(self.outline[:, 0].min()), float(self.outline[:, 0].max())]
            elif body.any():
                self.walls = [float(self.x0[body].min()) - self.D / 2,
                              float(self.x0[body].max()) + self.D / 2]
        self.body = ~self.table
        self.container = bool(len(self.walls))
        grav = sc.get("gravity")
        # None: not known (no readable scene); False: a scene without gravity
        self.gravity = (None if not sc else isinstance(grav, dict) and
                        (float(grav.get("g_m_s2", 0) or 0) > 0 or float(grav.get("N", 0) or 0) > 0))
        self.u_static, self.static_name = self.find_static()
        if self.u_static is not None and not np.any(self.u_static[0]) and not np.any(self.u_static[1]):
            self.u_static = None  # at rest at t = 0 (no gravity): nothing to subtract
            self.gravity = False

    def find_static(self):
        """(ux, uy) of the static state under gravity: the snapshot at t = 0
        (docs/result-files.md); (None, None) when the file has none."""
        for name in self.names[:1]:
            g = self.f["snapshots"][name]
            if "t" in g and float(g["t"][()]) == 0.0:
                ux, uy = self.read_u(name)
                return (ux, uy), name
        return None, None

    def read_u(self, name):
        g = self.f["snapshots"][name]
        where = f"{self.path}:/snapshots/{name}"
        for d in ("ux", "uy"):
            if d not in g:
                fail(f"{where}: expected the dataset {d}")
        ux = g["ux"][()].astype(float)
        uy = g["uy"][()].astype(float)
        if ux.shape != (self.n,) or uy.shape != (self.n,):
            fail(f"{where}: expected ux, uy of {self.n} values (the particles), got "
                 f"{ux.shape}, {uy.shape}")
        return ux, uy

    def snapshot(self, k):
        """(t, ux, uy, broken pairs [m][2]) of snapshot k."""
        name = self.names[k]
        g = self.f["snapshots"][name]
        where = f"{self.path}:/snapshots/{name}"
        ux, uy = self.read_u(name)
        t = float(g["t"][()]) if "t" in g else float("nan")
        broken = np.zeros((0, 2), dtype=np.int64)
        if "broken" in g:
            b = np.asarray(g["broken"][()])
            if b.size:
                if b.ndim != 2 or b.shape[1] != 2:
                    fail(f"{where}/broken: expected int pairs [k][2], got shape {b.shape}")
                broken = b.astype(np.int64)
                if broken.min() < 0 or broken.max() >= self.n:
                    fail(f"{where}/broken: expected indices 0..{self.n - 1} into /particles, "
                         f"got {broken.min()}..{broken.max()}")
        return t, ux, uy, broken

    def displacement(self, ux, uy):
        """The colour field: |u - u_static| (|u| without a static state)."""
        if self.u_static is None:
            return np.hypot(ux, uy)
        return np.hypot(ux - self.u_static[0], uy - self.u_static[1])

    def midpoints(self, pairs):
        """Reference midpoints [m][2] of bond pairs."""
        return np.column_stack([0.5 * (self.x0[pairs[:, 0]] + self.x0[pairs[:, 1]]),
                                0.5 * (self.y0[pairs[:, 0]] + self.y0[pairs[:, 1]])])

    def wall_contacts(self, x):
        """Particles whose deformed centre is within D/2 of a side wall (the
        contact test of kernels/walls.cpp)."""
        c = np.zeros(self.n, dtype=bool)
        if len(self.walls) == 2:
            c = self.body & ((x - self.walls[0] < self.D / 2) | (self.walls[1] - x < self.D / 2))
        return c

    def wall_gaps(self, k):
        """[(gap, t) left, (gap, t) right]: the largest gap (m) between a side
        wall and a particle of the column beside it (reference centre within
        D of the wall) in the snapshots 0..k, and that snapshot's time."""
        if len(self.walls) != 2:
            return []
        if not hasattr(self, "_gaps"):
            left = self.body & (self.x0 - self.walls[0] < self.D)
            right = self.body & (self.walls[1] - self.x0 < self.D)
            self._gaps = []
            for name in self.names:
                g = self.f["snapshots"][name]
                x = self.x0 + self.read_u(name)[0]
                t = float(g["t"][()]) if "t" in g else float("nan")
                gl = float(np.max(x[left] - self.walls[0])) - self.D / 2 if left.any() else 0.0
                gr = float(np.max(self.walls[1] - x[right])) - self.D / 2 if right.any() else 0.0
                self._gaps.append((t, gl, gr))
        out = []
        for side in (1, 2):
            j = max(range(k + 1), key=lambda i: self._gaps[i][side])
            out.append((self._gaps[j][side], self._gaps[j][0]))
        return out


def pair_keys(pairs):
    lo, hi = np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1])
    return lo * (1 << 32) + hi


class picture:
    """One PNG to draw: snapshot k, its title, and the snapshot whose broken
    bonds count as earlier (the previous stage end; None: all count as new)."""

    def __init__(self, k, title, png, before=None):
        self.k, self.title, self.png, self.before = k, title, png, before


class frame:
    """What every picture of one call shares: colour norm and axis limits."""

    def __init__(self, res, pics, scale):
        vmax, lo, hi = 0.0, [], []
        for p in pics:
            _, ux, uy, _ = res.snapshot(p.k)
            d = res.displacement(ux, uy)[res.body]
            if d.size:
                vmax = max(vmax, float(np.max(d)))
            x, y = res.x0 + ux, res.y0 + uy
            lo.append((x.min(), y.min()))
            hi.append((x.max(), y.max()))
        vmax = max(vmax, 1e-30)
        self.vmax = vmax
        if scale == "log":
            self.norm = LogNorm(vmin=vmax / 10**LOG_DECADES, vmax=vmax, clip=False)
        else:
            self.norm = Normalize(vmin=0.0, vmax=vmax)
        lo = np.min(np.array(lo + [(res.x0.min(), res.y0.min())]), axis=0) - res.D
        hi = np.max(np.array(hi + [(res.x0.max(), res.y0.max())]), axis=0) + res.D
        self.xlim = (float(lo[0]), float(hi[0]))
        self.ylim_def = (float(lo[1]), float(hi[1]))
        self.ylim_ref = (float(res.y0.min() - res.D), float(res.y0.max() + res.D))


def discs(ax, res, x, y, mask, **kw):
    d = np.full(int(mask.sum()), res.D)
    c = EllipseCollection(d, d, np.zeros(d.size), units="xy",
                          offsets=np.column_stack([x[mask], y[mask]]),
                          offset_transform=ax.transData, **kw)
    ax.add_collection(c)
    return c


def walls(ax, res, ylim, xy=None):
    """The side walls as grey bars; with the deformed positions xy, the
    heights where a particle touches a wall in black (the wall contacts).
    Returns the legend handles."""
    if len(res.walls) != 2:
        return []
    bottom = float(res.y0[res.table].max() + res.D / 2) if res.table.any() else ylim[0]
    ax.add_collection(LineCollection([[(xw, bottom), (xw, ylim[1])] for xw in res.walls],
                                     colors="0.7", linewidths=4, zorder=1, capstyle="butt"))
    handles = [Line2D([], [], color="0.7", lw=4, label="side wall")]
    if xy is not None:
        x, y = xy
        touch = res.wall_contacts(x)
        if touch.any():
            xw = np.where(x - res.walls[0] < res.D / 2, res.walls[0], res.walls[1])
            seg = [[(xw[i], y[i] - res.D / 2), (xw[i], y[i] + res.D / 2)]
                   for i in np.flatnonzero(touch)]
            ax.add_collection(LineCollection(seg, colors="black", linewidths=4, zorder=1,
                                             capstyle="butt"))
            handles.append(Line2D([], [], color="black", lw=4,
                                  label=f"touching a wall ({int(touch.sum())} particles)"))
    return handles


def wall_text(res, k):
    """The caption line on the walls: the largest gaps in the snapshots so far."""
    gaps = res.wall_gaps(k)
    if not gaps:
        return ""
    parts = []
    for side, (g, t) in zip(("left", "right"), gaps):
        parts.append(f"{side} wall: soil off it by up to {g:.3g} m ({time_text(t)})"
                     if g > 1e-3 * res.D else f"{side} wall: no gap above D/1000")
    return (f"{'; '.join(parts)}, in the {k + 1} snapshots up to this one (a wall pushes, never "
            "pulls: docs/result-files.md, collapse pictures)")


def draw(res, fr, pic, cmap):
    t, ux, uy, broken = res.snapshot(pic.k)
    x, y = res.x0 + ux, res.y0 + uy
    du = res.displacement(ux, uy)
    span_x = fr.xlim[1] - fr.xlim[0]
    h_def = (fr.ylim_def[1] - fr.ylim_def[0]) / span_x
    h_ref = (fr.ylim_ref[1] - fr.ylim_ref[0]) / span_x
    wide = h_def + h_ref < 1.2
    if wide:  # a wide section: the panels one above the other
        axes_w = 7.4  # inches of axes width (the colour bar beside)
        fig, (ad, ar) = plt.subplots(2, 1, figsize=(10.0, min(14.0, axes_w * (h_def + h_ref) + 1.9)),
                                     sharex=True, layout="constrained",
                                     gridspec_kw={"height_ratios": [h_def, h_ref]})
    else:  # a tall one: side by side
        axes_h = 8.0
        axes_w = min(4.2, axes_h / max(h_def, h_ref))
        fig, (ad, ar) = plt.subplots(1, 2, figsize=(2 * axes_w + 2.6, axes_h + 1.6),
                                     layout="constrained")
    # marker sizes in points: a disc of diameter D, a broken-bond mark of D/3 (at least 2 pt)
    pt_per_m = 72 * axes_w / span_x

    # deformed shape, coloured by the displacement since the static state
    handles = walls(ad, res, fr.ylim_def, (x, y))
    if res.outline is not None:
        ad.plot(np.append(res.outline[:, 0], res.outline[0, 0]),
                np.append(res.outline[:, 1], res.outline[0, 1]),
                ls="--", lw=0.8, color="0.3", zorder=3)
        handles.append(Line2D([], [], ls="--", lw=0.8, color="0.3", label="reference outline"))
    col = discs(ad, res, x, y, res.body, cmap=cmap, norm=fr.norm, linewidths=0, zorder=2)
    col.set_array(np.maximum(du[res.body], fr.norm.vmin) if isinstance(fr.norm, LogNorm)
                  else du[res.body])
    if res.table.any():
        discs(ad, res, x, y, res.table, facecolors="0.35", linewidths=0, zorder=2)
        handles.append(Line2D([], [], ls="", marker="o", color="0.35", label="table (rigid)"))
    if handles:
        ad.legend(handles=handles, loc="upper right", fontsize=7)
    ad.set_xlim(*fr.xlim)
    ad.set_ylim(*fr.ylim_def)
    ad.set_aspect("equal")
    ad.set_ylabel("y (m)")
    ad.set_title("deformed: x0 + u, y0 + u" + (" (relative to the table)" if res.container else "")
                 if wide else "deformed:\nx0 + u, y0 + u", fontsize=8, loc="left")

    # reference configuration with the broken bonds at their reference midpoints
    handles = walls(ar, res, fr.ylim_ref)
    discs(ar, res, res.x0, res.y0, res.body, facecolors="0.87", linewidths=0, zorder=2)
    if res.table.any():
        discs(ar, res, res.x0, res.y0, res.table, facecolors="0.35", linewidths=0, zorder=2)
    if len(broken):
        mid = res.midpoints(broken)
        new = np.ones(len(broken), dtype=bool)
        if pic.before is not None:
            earlier = res.snapshot(pic.before)[3]
            if len(earlier):
                new = ~np.isin(pair_keys(broken), pair_keys(earlier))
        s = max(2.0, pt_per_m * res.D / 3) ** 2
        groups = ((~new, OLD_COLOUR, "broken before the previous stage end"),
                  (new, NEW_COLOUR, "broken since the previous stage end"))
        if pic.before is None:
            groups = ((new, OLD_COLOUR, "broken bonds"),)
        for m, c, label in groups:
            if m.any():
                ar.scatter(mid[m, 0], mid[m, 1], s=s, c=c, lw=0, zorder=3)
                handles.append(Line2D([], [], ls="", marker="o", ms=4, color=c,
                                      label=f"{label} ({int(m.sum())})"))
    if handles:
        ar.legend(handles=handles, loc="upper right", fontsize=7)
    ar.set_xlim(*fr.xlim)
    ar.set_ylim(*fr.ylim_ref)
    ar.set_aspect("equal")
    ar.set_xlabel("x (m)")
    ar.set_ylabel("y0 (m)")
    ar.set_title("reference: x0, y0, the broken bonds at the midpoints of their two particles "
                 "(the failure line)" if wide else "reference: x0, y0,\nbroken bonds at midpoints",
                 fontsize=8, loc="left")
    note_text = wall_text(res, pic.k)
    if note_text:
        fig.supxlabel(note_text, fontsize=7)

    if res.u_static is not None:
        label = "|u - u_static| (m): displacement since the static state under gravity"
    elif res.gravity is False:
        label = "|u| (m): displacement (no gravity: no static stage)"
    else:
        label = "|u| (m), settlement under gravity included\n(no static state at t = 0 in the file)"
    fig.colorbar(col, ax=[ad, ar], label=label, shrink=0.9 if wide else 0.6, pad=0.02,
                 extend="min" if isinstance(fr.norm, LogNorm) else "neither")
    fig.suptitle(pic.title, fontsize=10)
    fig.savefig(pic.png, dpi=120)
    plt.close(fig)
    print(pic.png)


def time_text(t):
    return "" if np.isnan(t) else f"t = {t:.6g} s"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("result_dir", help="the run's directory (or its result.h5)")
    ap.add_argument("--snapshot", type=int, nargs="+", metavar="K",
                    help="snapshot indices to draw (negative: from the end)")
    ap.add_argument("--all-stages", action="store_true",
                    help="one PNG per stage of /collapse, plus collapse_final.png")
    ap.add_argument("--out", help="directory for the PNGs (default: RESULT_DIR)")
    ap.add_argument("--colour-scale", choices=("log", "linear"), default="log",
                    help="the colour scale shared by all pictures (default: log)")
    a = ap.parse_args()

    path = a.result_dir
    if os.path.isdir(path):
        path = os.path.join(path, "result.h5")
    if not os.path.isfile(path):
        fail(f"{path}: no such file (expected a run directory with result.h5)")
    out = a.out or os.path.dirname(os.path.abspath(path))
    os.makedirs(out, exist_ok=True)

    res = result(path)
    ns = len(res.names)
    if ns == 0:
        fail(f"{path}: no complete snapshot to draw (/snapshots is empty or missing)")
    if res.u_static is None and res.gravity is not False:
        note(f"{path}: no snapshot at t = 0 (the static state under gravity): colouring by |u|, "
             "the settlement under gravity included")
    scene = attr_text(res.f, "scene_name")
    prefix = f"{scene}: " if scene else ""
    rep = res.report
    stage_snaps = sorted({int(s) for s in rep["snapshot"] if 0 <= int(s) < ns}) if rep else []

    def before(k):  # the previous stage end's snapshot, or None
        b = [s for s in stage_snaps if s < k]
        return b[-1] if b else None

    pics = []
    for k in a.snapshot or []:
        kk = k + ns if k < 0 else k
        if not 0 <= kk < ns:
            fail(f"--snapshot {k}: expected -{ns} <= K < {ns} ({ns} complete snapshots)")
        t = res.snapshot(kk)[0]
        pics.append(picture(kk, f"{prefix}snapshot {kk}, {time_text(t)}",
                            os.path.join(out, f"snapshot_{kk}.png"), before(kk)))

    if a.all_stages:
        if rep is None or len(rep["stage"]) == 0:
            note(f"{path}: no stage report (/collapse absent or empty): collapse_final.png only")
        else:
            for r in range(len(rep["stage"])):
                stage, snap = int(rep["stage"][r]), int(rep["snapshot"][r])
                if not 0 <= snap < ns:
                    note(f"{path}: stage {stage}: snapshot {snap} is not there "
                         f"({ns} complete snapshots); skipped")
                    continue
                title = (f"{prefix}stage {stage}: {100 * float(rep['amplitude_m_s2'][r]):.6g} gal, "
                         f"end t = {float(rep['t_end_s'][r]):.6g} s\n"
                         f"slope-top permanent displacement {float(rep['slope_top_ux_m'][r]):.4g} m "
                         f"(x, since the static state), slipping bonds {int(rep['slipping'][r])}, "
                         f"broken bonds {int(rep['broken'][r])}")
                pics.append(picture(snap, title, os.path.join(out, f"collapse_stage_{stage}.png"),
                                    before(snap)))

    if a.all_stages or not a.snapshot:
        last = ns - 1
        t = res.snapshot(last)[0]
        title = f"{prefix}final: snapshot {last}, {time_text(t)}"
        if rep is not None and len(rep["stage"]):
            r = len(rep["stage"]) - 1
            title += (f"\nlast stage {int(rep['stage'][r])} "
                      f"({100 * float(rep['amplitude_m_s2'][r]):.6g} gal): slope-top "
                      f"{float(rep['slope_top_ux_m'][r]):.4g} m, broken bonds "
                      f"{int(rep['broken'][r])}")
        pics.append(picture(last, title, os.path.join(out, "collapse_final.png"), before(last)))

    fr = frame(res, pics, a.colour_scale)
    cmap = plt.get_cmap("viridis").copy()
    for p in pics:
        draw(res, fr, p, cmap)


if __name__ == "__main__":
    main()
