#!/usr/bin/python3
"""Write a CalculiX (ccx 2.20) input deck of the wave-slope scene.

The scene is the shared case wave-slope (cases/wave-slope.toml) in the
variant of tests/data/refs/README.md (cases/wave-slope-uniform5.toml): Rayleigh damping h = 5 % in all three layers
(CalculiX's Rayleigh damping is one global pair ALPHA, BETA, so the
layer-wise 7/3/3 % case cannot be expressed). Plane strain, SI units, unit
thickness.

Mesh (structured, all quadrilaterals, element size about h):
  * node columns at x positions X[c] with breakpoints 0, 200, XF, 761, 1200,
    1600 (XF = 600 - 2*161 = 278), so the crest (200) and plain (1200)
    receivers, the slope top (600, 261) and the toe (761, 100) are nodes;
  * rows: rock 0..40, ground 40..100 and soft 100..261, each layer divided
    evenly (about h), the soft layer into an even number Ns of rows so the
    mid-face receiver (680.5, 180.5) is a node;
  * below y = 100 every column is vertical. Above it, columns with
    X <= XF are vertical up to y = 261; columns with XF <= X <= 761 are
    straight lines from (X, 100) to (XF + (X - XF) * 322/483, 261), a fan
    whose last line is the 45-degree face itself. Rows stay horizontal, so
    the layer interfaces are mesh lines and the face is followed exactly.
    Price: the fan elements are sheared (up to 45 degrees at the face) and
    narrower at the top (2/3 of the base width), e.g. 8.05 m wide at y = 100
    and 5.37 m at y = 261 for h = 8.

Elements: CalculiX expands CPE4 into C3D8 anyway; this script writes the
C3D8 slab itself (one element through the unit thickness, u_z = 0 at every
node). With the front and back nodes loaded alike that is exactly the
plane-strain bilinear quadrilateral with 2x2 Gauss points, and it avoids two
things ccx 2.20 does with CPE4 nodes: a *CLOAD on a 2D node acted twice as
strongly as on the slab (checked on a free block), and *NODE PRINT V printed
zero velocities for the 2D nodes.

Materials (seed Table 1): rho = unit weight / 9.81, E = 2 G (1 + nu).
Damping: *DAMPING, ALPHA = hd a1, BETA = hd a2 with a1 = 2 w1 w2/(w1 + w2),
a2 = 2/(w1 + w2), w = 2 pi f, f1 = 2 Hz, f2 = 8 Hz, hd = 0.05.

Base (Lysmer): at every base node a DASHPOTA to a fixed ground node
--dashpot-length (1000 m) to the left (horizontal, c = rho Vs L) and one as
far below (vertical, c = rho Vp L), rock values, L the node's tributary
length; each slab node gets half. The length matters: ccx orients a
DASHPOTA along the deformed line between its nodes even in a linear step,
so a base node displaced by u tilts a dashpot of length l by u/l; with
l = 1 m (u ~ 5 mm) that coupled the two directions and changed the
receivers by 0.3-0.9 % against the same model with fixed directions
(q4_check.py); 1000 m makes it < 1e-5. 2E input: nodal forces F = 2 c e'(t) in x and y at once,
e'(t) = A (t - t0) exp(-(pi fc (t - t0))^2), A = 1 m/s2, fc = 4 Hz,
t0 = 0.5 s, as an *AMPLITUDE table every --amp-dt seconds (ccx interpolates
it linearly).

Time integration: *DYNAMIC, DIRECT, ALPHA=0 (Hilber-Hughes-Taylor with
alpha = 0, i.e. the trapezoidal Newmark rule, no numerical dissipation),
fixed increment --dt, consistent mass (ccx implicit). The explicit mode of
ccx 2.20 cannot run this model: it stops on BETA != 0 and ignores DASHPOTA
elements (see bench/calculix/README.md).

Output: *NODE PRINT of velocities V every increment at the surface nodes
that carry the receivers (z = 0 face); bench/calculix/extract.py
differentiates them. A sidecar <deck>.json names the receiver nodes and the
linear-interpolation weights along the surface edge.

Usage: make_deck.py --h 8 --duration 3.0 --out deck.inp [--dt 0.001] [--plot-mesh mesh.png]
"""

import argparse
import json
import math
import sys

import numpy as np

G_ACC = 9.81
# name: (unit weight N/m3, shear modulus Pa, Poisson ratio)
MATERIALS = {
    "ROCK": (26.0e3, 11000.0e6, 0.35),
    "GROUND": (25.0e3, 4200.0e6, 0.37),
    "SOFT": (20.0e3, 720.0e6, 0.40),
}
RECEIVERS = [  # name, x, y (shared case, Table "Receivers")
    ("slope-top", 600.0, 261.0),
    ("crest", 200.0, 261.0),
    ("mid-face", 680.5, 180.5),
    ("toe", 761.0, 100.0),
    ("plain", 1200.0, 100.0),
]
X_TOP, X_TOE, Y_TOP, Y_TOE, Y_ROCK, X_END = 600.0, 761.0, 261.0, 100.0, 40.0, 1600.0
SLOPE_H = Y_TOP - Y_TOE          # 161 m, equal to the face's horizontal extent
FAN_TOP = 2.0 * SLOPE_H          # width of the fan at y = 261
X_FAN = X_TOP - FAN_TOP          # 278 m, left edge of the fan


def material_constants(name):
    gamma, g, nu = MATERIALS[name]
    rho = gamma / G_ACC
    e = 2.0 * g * (1.0 + nu)
    vs = math.sqrt(g / rho)
    vp = math.sqrt(2.0 * g * (1.0 - nu) / ((1.0 - 2.0 * nu) * rho))
    return rho, e, nu, vs, vp


def rayleigh(hd, f1, f2):
    w1, w2 = 2.0 * math.pi * f1, 2.0 * math.pi * f2
    return hd * 2.0 * w1 * w2 / (w1 + w2), hd * 2.0 / (w1 + w2)


def divisions(length, h, even=False):
    n = max(1, int(math.floor(length / h + 0.5)))
    if even:
        n = max(2, 2 * int(math.floor(length / (2.0 * h) + 0.5)))
    return n


def build_mesh(h):
    """2D structured mesh. Returns nodes (N x 2), quads (E x 4, CCW),
    element layer names, base node ids, surface polyline node ids."""
    breaks = [0.0, 200.0, X_FAN, X_TOE, 1200.0, X_END]
    xs = [0.0]
    for a, b in zip(breaks[:-1], breaks[1:]):
        n = divisions(b - a, h)
        xs.extend(a + (b - a) * (k + 1) / n for k in range(n))
    xs = np.array(xs)
    ys_low = [0.0]
    for a, b in ((0.0, Y_ROCK), (Y_ROCK, Y_TOE)):
        n = divisions(b - a, h)
        ys_low.extend(a + (b - a) * (k + 1) / n for k in range(n))
    n_low = len(ys_low) - 1                  # element rows below y = 100
    n_rock = divisions(Y_ROCK, h)
    ns = divisions(SLOPE_H, h, even=True)    # element rows in the soft layer
    c_toe = int(np.argmin(abs(xs - X_TOE)))
    assert abs(xs[c_toe] - X_TOE) < 1e-9

    nid = {}
    coords = []

    def add(key, x, y):
        nid[key] = len(coords) + 1
        coords.append((x, y))

    for c, x in enumerate(xs):
        for r, y in enumerate(ys_low):
            add((c, r), x, y)
        if c <= c_toe:
            if x <= X_FAN + 1e-9:
                xtop = x
            else:
                xtop = X_FAN + (x - X_FAN) * FAN_TOP / (X_TOE - X_FAN)
            for j in range(1, ns + 1):
                f = j / ns
                add((c, n_low + j), x + (xtop - x) * f, Y_TOE + SLOPE_H * f)

    quads, layers = [], []
    for c in range(len(xs) - 1):
        top = n_low + ns if c < c_toe else n_low
        for r in range(top):
            quads.append((nid[(c, r)], nid[(c + 1, r)], nid[(c + 1, r + 1)], nid[(c, r + 1)]))
            layers.append("ROCK" if r < n_rock else ("GROUND" if r < n_low else "SOFT"))

    base = [nid[(c, 0)] for c in range(len(xs))]
    surface = [nid[(c, n_low + ns)] for c in range(c_toe + 1)]          # crest and fan top
    surface += [nid[(c_toe, n_low + j)] for j in range(ns - 1, -1, -1)]  # down the face
    surface += [nid[(c, n_low)] for c in range(c_toe + 1, len(xs))]      # toe plain
    info = dict(columns=len(xs) - 1, rows_rock=n_rock, rows_ground=n_low - n_rock,
                rows_soft=ns, fan_left=X_FAN)
    return np.array(coords), np.array(quads), layers, base, surface, info


def receiver_weights(coords, surface):
    """Each receiver as [(node, weight), ...] on the surface polyline."""
    out = {}
    for name, x, y in RECEIVERS:
        p = np.array([x, y])
        best = None
        for a, b in zip(surface[:-1], surface[1:]):
            pa, pb = coords[a - 1], coords[b - 1]
            d = pb - pa
            t = float(np.clip(np.dot(p - pa, d) / np.dot(d, d), 0.0, 1.0))
            dist = float(np.linalg.norm(pa + t * d - p))
            if best is None or dist < best[0] - 1e-12:
                best = (dist, a, b, t)
        dist, a, b, t = best
        if dist > 1e-6:
            sys.exit(f"receiver {name} is {dist} m off the surface")
        if t < 1e-9:
            out[name] = [(a, 1.0)]
        elif t > 1.0 - 1e-9:
            out[name] = [(b, 1.0)]
        else:
            out[name] = [(a, 1.0 - t), (b, t)]
    return out


def incident_velocity(t, amp=1.0, fc=4.0, t0=0.5):
    tau = t - t0
    return amp * tau * np.exp(-(math.pi * fc * tau) ** 2)


def fmt_ids(ids, per_line=16):
    ids = list(ids)
    return "\n".join(", ".join(str(i) for i in ids[k:k + per_line])
                     for k in range(0, len(ids), per_line)) + "\n"


def write_deck(args):
    coords, quads, layers, base, surface, info = build_mesh(args.h)
    rec = receiver_weights(coords, surface)
    alpha, beta = rayleigh(args.damping, args.f1, args.f2)
    rho_r, _, _, vs_r, vp_r = material_constants("ROCK")

    # tributary length of each base node
    xb = coords[np.array(base) - 1, 0]
    trib = np.zeros(len(base))
    seg = np.diff(xb)
    trib[:-1] += 0.5 * seg
    trib[1:] += 0.5 * seg
    assert abs(trib.sum() - X_END) < 1e-6

    n2 = len(coords)
    # node ids: 2D node n at z = 0 keeps n, its back twin (z = 1) is n + n2, the
    # dashpots' ground nodes follow; compact, since ccx sizes arrays by the
    # largest node id (ids offset by 1e6 made a 16 m run 50 times slower)
    Z_OFFSET = n2
    out = []
    w = out.append
    w("** wave-slope scene, uniform 5 % Rayleigh damping variant: bench/calculix/make_deck.py\n")
    w(f"** h={args.h} m: {info['columns']} columns, rows rock/ground/soft="
      f"{info['rows_rock']}/{info['rows_ground']}/{info['rows_soft']}, "
      f"{n2} 2D nodes, {len(quads)} quads; C3D8 slab of unit thickness, u_z=0\n")
    w(f"** Rayleigh alpha={alpha:.9e} 1/s beta={beta:.9e} s; dt={args.dt} s, duration={args.duration} s\n")
    w("*HEADING\nwave-slope uniform5 plane strain (C3D8 slab)\n")
    w("*NODE, NSET=NSOLID\n")
    for k, (x, y) in enumerate(coords, start=1):
        w(f"{k}, {x:.10g}, {y:.10g}, 0.\n")
    for k, (x, y) in enumerate(coords, start=1):
        w(f"{k + Z_OFFSET}, {x:.10g}, {y:.10g}, 1.\n")
    # ground nodes of the dashpots: l to the left (horizontal) and l below (vertical)
    dl = args.dashpot_length
    gid = 2 * n2
    ground_h, ground_v = {}, {}
    w("*NODE, NSET=NGROUND\n")
    for n in base:
        x, y = coords[n - 1]
        for z, nn in ((0.0, n), (1.0, n + Z_OFFSET)):
            gid += 1
            ground_h[nn] = gid
            w(f"{gid}, {x - dl:.10g}, {y:.10g}, {z:g}\n")
            gid += 1
            ground_v[nn] = gid
            w(f"{gid}, {x:.10g}, {y - dl:.10g}, {z:g}\n")

    for name in ("ROCK", "GROUND", "SOFT"):
        w(f"*ELEMENT, TYPE=C3D8, ELSET=E{name}\n")
        for i, (q, lay) in enumerate(zip(quads, layers), start=1):
            if lay == name:
                a, b, c, d = (int(v) for v in q)
                w(f"{i}, {a}, {b}, {c}, {d}, {a + Z_OFFSET}, {b + Z_OFFSET}, {c + Z_OFFSET}, {d + Z_OFFSET}\n")
    eid = len(quads)

    # dashpots, grouped by coefficient (one *DASHPOT card per group)
    groups = {}
    if not args.no_dashpots:
        for n, L in zip(base, trib):
            for nn in (n, n + Z_OFFSET):
                for kind, g, cval in (("H", ground_h[nn], 0.5 * rho_r * vs_r * L),
                                      ("V", ground_v[nn], 0.5 * rho_r * vp_r * L)):
                    key = (kind, float(f"{cval:.9e}"))
                    eid += 1
                    groups.setdefault(key, []).append((eid, nn, g))
    for k, (key, elems) in enumerate(sorted(groups.items())):
        w(f"*ELEMENT, TYPE=DASHPOTA, ELSET=D{k + 1}\n")
        for e, a, b in elems:
            w(f"{e}, {b}, {a}\n")

    w("*NSET, NSET=NBASE\n" + fmt_ids(list(base) + [n + Z_OFFSET for n in base]))
    rec_nodes = sorted({n for v in rec.values() for n, _ in v})
    w("*NSET, NSET=NREC\n" + fmt_ids(rec_nodes))
    w("*BOUNDARY\nNGROUND, 1, 3\nNSOLID, 3, 3\n")

    for name in ("ROCK", "GROUND", "SOFT"):
        rho, e, nu, _, _ = material_constants(name)
        w(f"*MATERIAL, NAME={name}\n*ELASTIC\n{e:.10e}, {nu:.4f}\n*DENSITY\n{rho:.10e}\n")
        w(f"*SOLID SECTION, ELSET=E{name}, MATERIAL={name}\n")
    for k, (key, _) in enumerate(sorted(groups.items())):
        w(f"*DASHPOT, ELSET=D{k + 1}\n\n{key[1]:.9e}\n")
    w(f"*DAMPING, ALPHA={alpha:.10e}, BETA={beta:.10e}\n")

    # incident velocity e'(t); force amplitude per node = 2 * (c/2) * e'(t)
    ta = np.arange(0.0, args.duration + args.amp_dt * 0.5, args.amp_dt)
    ea = incident_velocity(ta) * args.input_scale
    w("*AMPLITUDE, NAME=EVEL\n")
    pairs = [f"{t:.6f}, {v:.10e}" for t, v in zip(ta, ea)]
    for k in range(0, len(pairs), 4):
        w(", ".join(pairs[k:k + 4]) + "\n")

    nincr = int(round(args.duration / args.dt))
    w(f"*STEP, INC={nincr + 10}\n")
    w(f"*DYNAMIC, DIRECT, ALPHA=0.\n{args.dt:.10g}, {args.duration:.10g}\n")
    w("*CLOAD, AMPLITUDE=EVEL\n")
    for n, L in zip(base, trib):
        fx = rho_r * vs_r * L   # 2 * (c_h / 2): each slab node carries half of c
        fy = rho_r * vp_r * L
        for nn in (n, n + Z_OFFSET):
            w(f"{nn}, 1, {fx:.10e}\n{nn}, 2, {fy:.10e}\n")
    w(f"*NODE PRINT, NSET=NREC, FREQUENCY={args.print_every}\nV\n")
    w("*END STEP\n")

    with open(args.out, "w") as f:
        f.write("".join(out))

    meta = dict(
        deck=args.out, h=args.h, duration=args.duration, dt=args.dt, amp_dt=args.amp_dt,
        print_every=args.print_every, damping=args.damping, f1=args.f1, f2=args.f2,
        alpha=alpha, beta=beta, input_scale=args.input_scale, dashpots=not args.no_dashpots,
        mass="consistent (ccx implicit *DYNAMIC)", element="C3D8 slab (plane strain, 2x2x2 Gauss)",
        nodes_2d=int(n2), quads=int(len(quads)), mesh=info,
        receivers={k: [[int(n), float(wt)] for n, wt in v] for k, v in rec.items()},
        receiver_xy={name: [x, y] for name, x, y in RECEIVERS},
    )
    with open(args.out.rsplit(".", 1)[0] + ".json", "w") as f:
        json.dump(meta, f, indent=1)
    print(f"make_deck: h={args.h} {info['columns']} columns, rows {info['rows_rock']}/"
          f"{info['rows_ground']}/{info['rows_soft']}, {n2} 2D nodes, {len(quads)} quads, "
          f"{sum(len(v) for v in groups.values())} dashpots, {nincr} increments -> {args.out}")


def plot_mesh(h, path, xlim=(150.0, 900.0)):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    coords, quads, layers, _, surface, info = build_mesh(h)
    colour = {"ROCK": "#bbbbbb", "GROUND": "#ddcc99", "SOFT": "#aadd88"}
    fig, ax = plt.subplots(figsize=(12, 4.2))
    ax.add_collection(PolyCollection([coords[q - 1] for q in quads], facecolors=[colour[k] for k in layers],
                                     edgecolors="k", linewidths=0.3))
    s = coords[np.array(surface) - 1]
    ax.plot(s[:, 0], s[:, 1], "r-", lw=0.8)
    for name, x, y in RECEIVERS:
        ax.plot(x, y, "bo", ms=4)
        ax.annotate(name, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_xlim(*xlim)
    ax.set_ylim(0, 275)
    ax.set_aspect("equal")
    ax.set_title(f"wave-slope C3D8-slab mesh, h = {h:g} m: rows rock/ground/soft = "
                 f"{info['rows_rock']}/{info['rows_ground']}/{info['rows_soft']}, "
                 f"{len(coords)} nodes, {len(quads)} elements (x = {xlim[0]:g}..{xlim[1]:g} m shown)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--h", type=float, required=True, help="element size, m (8 main, 16 CI)")
    ap.add_argument("--duration", type=float, default=3.0)
    ap.add_argument("--dt", type=float, default=0.001, help="fixed increment, s (should divide 0.005)")
    ap.add_argument("--amp-dt", type=float, default=0.0005, help="interval of the input table, s")
    ap.add_argument("--print-every", type=int, default=1, help="print velocities every N increments")
    ap.add_argument("--damping", type=float, default=0.05, help="uniform Rayleigh damping ratio")
    ap.add_argument("--f1", type=float, default=2.0)
    ap.add_argument("--f2", type=float, default=8.0)
    ap.add_argument("--input-scale", type=float, default=1.0,
                    help="multiplies the input (1; -1 or 0 only to show the test catches a broken input)")
    ap.add_argument("--no-dashpots", action="store_true",
                    help="omit the base dashpots (only to show the test catches it)")
    ap.add_argument("--dashpot-length", type=float, default=1000.0,
                    help="distance of the dashpots' fixed ends, m (ccx orients them by the deformed geometry)")
    ap.add_argument("--out", help="deck to write")
    ap.add_argument("--plot-mesh", metavar="PNG", help="also draw the mesh near the slope")
    args = ap.parse_args()
    if args.plot_mesh:
        plot_mesh(args.h, args.plot_mesh)
    if args.out:
        write_deck(args)
    elif not args.plot_mesh:
        ap.error("give --out and/or --plot-mesh")


if __name__ == "__main__":
    main()
