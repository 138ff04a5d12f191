#!/usr/bin/python3
"""Write a LAMMPS data file (atom_style bond) for the 2D "wave-slope" lattice.

Geometry (metres, per unit thickness in z):
  * square lattice of spacing D, particle centres at (D/2 + i D, D/2 + j D);
  * a particle is kept when its centre lies strictly inside the polygon
      (0,0) - (1600,0) - (1600,100) - (761,100) - (600,261) - (0,261),
    i.e. 0 < x < 1600, 0 < y < h(x) with
      h(x) = 261               for x <= 600,
      h(x) = 261 - (x - 600)   for 600 < x < 761   (45-degree slope),
      h(x) = 100               for x >= 761.
Bonds: every pair whose centre distance is < re = RE_FACTOR * D (2.1 D by
default: the 12 neighbours at D, sqrt(2) D and 2 D), each pair listed once.
One bond type per distinct distance, so each type gets its own equilibrium
length.

Besides the data file, the script prints the counts and writes a LAMMPS
include file (``--params``) that defines per-type bond coefficients and the
time step: 0.9 of the velocity-Verlet stability limit 2/omega_max, where
omega_max is the highest phonon frequency of the infinite lattice with these
springs (computed from the dynamical matrix sampled over the Brillouin zone).

LAMMPS' bond_style harmonic uses E = K (r - r0)^2, i.e. the spring constant
(force per displacement) is k = 2 K.  ``--k`` gives k for the nearest
neighbour bond in N/m; farther bonds are weighted by the MPS kernel
w(r) = re/r - 1 relative to w(D), to mimic the MPS weighting (this changes
only the time step, not the cost per step).
"""

import argparse
import math
import sys

import numpy as np


def surface_height(x):
    return np.where(x <= 600.0, 261.0,
                    np.where(x >= 761.0, 100.0, 261.0 - (x - 600.0)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", required=True, help="LAMMPS data file to write")
    ap.add_argument("--params", help="LAMMPS include file with bond_coeff and timestep")
    ap.add_argument("--D", type=float, default=2.0, help="lattice spacing [m] (default 2)")
    ap.add_argument("--re-factor", type=float, default=2.1, help="bond cutoff re / D (default 2.1)")
    ap.add_argument("--rho", type=float, default=2000.0, help="density [kg/m^3] (default 2000)")
    ap.add_argument("--k", type=float, default=1.0e9,
                    help="spring constant k=2K of the nearest-neighbour bond [N/m] (default 1e9)")
    ap.add_argument("--v0", type=float, default=1.0e-2,
                    help="initial velocity components uniform in [-v0,v0] [m/s] (default 0.01)")
    ap.add_argument("--seed", type=int, default=12345, help="RNG seed (default 12345)")
    ap.add_argument("--dt-safety", type=float, default=0.9, help="fraction of stable dt (default 0.9)")
    a = ap.parse_args(argv)

    D = a.D
    re = a.re_factor * D
    nx = int(round(1600.0 / D))
    ny = int(math.ceil(261.0 / D))

    # --- particles -------------------------------------------------------
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="xy")  # row-major in y
    x = D / 2 + ii * D
    y = D / 2 + jj * D
    inside = (x > 0.0) & (x < 1600.0) & (y > 0.0) & (y < surface_height(x))
    grid_id = np.full((ny, nx), -1, dtype=np.int64)  # 0-based atom index or -1
    n = int(inside.sum())
    grid_id[inside] = np.arange(n)
    px = x[inside]
    py = y[inside]

    # --- neighbour offsets (half set, each pair once) ----------------------
    m = int(math.ceil(a.re_factor))
    offsets = []
    for dj in range(-m, m + 1):
        for di in range(-m, m + 1):
            if (dj, di) <= (0, 0):           # keep the lexicographically positive half
                continue
            r = D * math.hypot(di, dj)
            if r < re:
                offsets.append((di, dj, r))
    # bond types by distance
    dists = sorted({round(r, 9) for _, _, r in offsets})
    type_of = {d: t + 1 for t, d in enumerate(dists)}

    b1, b2, bt = [], [], []
    for di, dj, r in offsets:
        # source cells (j, i) whose partner (j+dj, i+di) is inside the grid
        j0, j1 = max(0, -dj), min(ny, ny - dj)
        i0, i1 = max(0, -di), min(nx, nx - di)
        src = grid_id[j0:j1, i0:i1]
        dst = grid_id[j0 + dj:j1 + dj, i0 + di:i1 + di]
        ok = (src >= 0) & (dst >= 0)
        b1.append(src[ok])
        b2.append(dst[ok])
        bt.append(np.full(int(ok.sum()), type_of[round(r, 9)], dtype=np.int64))
    b1 = np.concatenate(b1)
    b2 = np.concatenate(b2)
    bt = np.concatenate(bt)
    order = np.lexsort((b2, b1))        # group bonds by first atom (memory locality)
    b1, b2, bt = b1[order], b2[order], bt[order]
    nb = b1.size

    # --- velocities ------------------------------------------------------
    rng = np.random.default_rng(a.seed)
    v = rng.uniform(-a.v0, a.v0, size=(n, 2))
    v -= v.mean(axis=0)                 # zero net linear momentum (equal masses)

    mass = a.rho * D * D                # per unit thickness

    # --- spring constants (MPS kernel weighting) and stable time step ------
    def w(r):
        return re / r - 1.0
    k_of = {d: a.k * w(d) / w(D) for d in dists}
    # dynamical matrix of the infinite lattice, omega^2 = eig(Dm(q)),
    # Dm(q) = (2/m) sum_{half set} k e e^T (1 - cos q.r)
    nq = 64
    qs = np.linspace(0.0, math.pi / D, nq + 1)
    qx, qy = np.meshgrid(qs, qs)
    dxx = np.zeros_like(qx); dxy = np.zeros_like(qx); dyy = np.zeros_like(qx)
    for di, dj, r in offsets:
        k = k_of[round(r, 9)]
        ex, ey = di * D / r, dj * D / r
        c = 2.0 * k / mass * (1.0 - np.cos(qx * di * D + qy * dj * D))
        dxx += c * ex * ex; dxy += c * ex * ey; dyy += c * ey * ey
    lam_max = 0.5 * (dxx + dyy) + np.sqrt(0.25 * (dxx - dyy) ** 2 + dxy ** 2)
    omega_max = math.sqrt(float(lam_max.max()))
    dt_stable = 2.0 / omega_max
    dt = a.dt_safety * dt_stable

    # --- write data file -------------------------------------------------
    zhalf = D / 2
    with open(a.output, "w") as f:
        f.write("mpsquake wave-slope lattice D=%g re=%g*D rho=%g seed=%d\n\n"
                % (D, a.re_factor, a.rho, a.seed))
        f.write("%d atoms\n%d bonds\n1 atom types\n%d bond types\n\n" % (n, nb, len(dists)))
        f.write("0 1600 xlo xhi\n0 261 ylo yhi\n%.10g %.10g zlo zhi\n\n"
                % (-zhalf, zhalf))
        f.write("Masses\n\n1 %.10g\n\n" % mass)
        f.write("Atoms # bond\n\n")
        ids = np.arange(1, n + 1)
        np.savetxt(f, np.column_stack([ids, np.ones(n), np.ones(n), px, py, np.zeros(n)]),
                   fmt="%d %d %d %.10g %.10g %.10g")
        f.write("\nVelocities\n\n")
        np.savetxt(f, np.column_stack([ids, v[:, 0], v[:, 1], np.zeros(n)]),
                   fmt="%d %.10e %.10e %g")
        f.write("\nBonds\n\n")
        np.savetxt(f, np.column_stack([np.arange(1, nb + 1), bt, b1 + 1, b2 + 1]),
                   fmt="%d %d %d %d")

    if a.params:
        with open(a.params, "w") as f:
            f.write("# generated by make_lattice.py: harmonic E = K (r-r0)^2, K = k/2\n")
            for d in dists:
                f.write("bond_coeff %d %.10g %.10g   # r0 = %.6g m, k = %.6g N/m\n"
                        % (type_of[d], k_of[d] / 2.0, d, d, k_of[d]))
            f.write("variable dt equal %.10g   # %.2f x stable %.6g s (omega_max %.6g rad/s)\n"
                    % (dt, a.dt_safety, dt_stable, omega_max))
            skin = 0.25 * D
            f.write("variable skin equal %.10g\n" % skin)
            f.write("variable commcut equal %.10g   # max(re, 1.5 r0max) + skin\n"
                    % (max(re, 1.5 * max(dists)) + skin))

    counts = np.bincount(np.concatenate([b1, b2]), minlength=n)
    print("particles %d" % n)
    print("bonds %d (%.3f per particle; neighbours per particle max %d, interior 12 expected)"
          % (nb, nb / n, counts.max()))
    for d in dists:
        print("  bond type %d: r0 = %.6g m, count %d, k = %.6g N/m"
              % (type_of[d], d, int((bt == type_of[d]).sum()), k_of[d]))
    print("mass %.6g kg, omega_max %.6g rad/s, dt_stable %.6g s, dt %.6g s"
          % (mass, omega_max, dt_stable, dt))
    return 0


if __name__ == "__main__":
    sys.exit(main())
