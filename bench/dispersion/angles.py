#!/usr/bin/python3
"""Plane-wave phase speed against propagation direction: the linearised MPS
lattice (re = 2.1 D, the spec's Eqs. 1-16 with the torque rule, infinite
square lattice) and the bilinear quadrilateral (Q4, 2x2 Gauss, lumped and
consistent mass) of the FEM reference, for the wave-slope case's soft ground
(720 MPa, nu = 0.40, 20 kN/m3), in particles / elements per wavelength.

  /usr/bin/python3 bench/dispersion/angles.py [--re 2.1]

The MPS column at 0 degrees equals lattice_plane_wave_speed (sim/
verification_lattice.cpp, bench/results/epyc-2c-avx512/2026-12-14-dispersion/dispersion_modecheck.csv,
lattice_speed_semidiscrete): 593.3035 and 1436.2069 m/s at 20 ppw. No time
integration (semi-discrete).
"""
import argparse

import numpy as np

RHO = 20e3 / 9.81
MU = 720e6
NU = 0.40
LAM = 2 * MU * NU / (1 - 2 * NU)
VS = np.sqrt(MU / RHO)
VP = np.sqrt((LAM + 2 * MU) / RHO)


def mps_speeds(ppw, ang, re):
    D = 1.0
    R = int(np.ceil(re)) + 1
    nb = [(a, b, re / np.hypot(a, b) - 1) for a in range(-R, R + 1) for b in range(-R, R + 1)
          if 0 < np.hypot(a, b) < re]
    n0 = sum(w for _, _, w in nb)
    d = 2
    kn, kp, kpf = D * D * 4 * d / n0, d / n0, D * D * d / n0
    k = 2 * np.pi / (ppw * D)
    kv = k * np.array([np.cos(ang), np.sin(ang)])
    K = np.zeros((3, 3), complex)
    for col in range(3):
        q = np.zeros(3, complex)
        q[col] = 1
        U, Th = q[:2], q[2]
        bonds = []
        for a, b, w in nb:
            r0 = np.array([a, b], float) * D
            L = np.linalg.norm(r0)
            ph = np.exp(1j * kv @ r0)
            # u_ij = (u_j - u_i) - theta_ij z x r0, theta_ij the mean rotation (linearised Eq. 2)
            uij = U * (ph - 1) + Th * (1 + ph) / 2 * np.array([r0[1], -r0[0]])
            bonds.append((r0, L, r0 / L, ph, w, uij))
        P = sum(-LAM * kp * w * (uij @ e) / L for r0, L, e, ph, w, uij in bonds)  # Eq. 13
        f = np.zeros(2, complex)
        tq = 0
        for r0, L, e, ph, w, uij in bonds:
            f += kn * MU * w * uij / L ** 2            # normal + shear, Eqs. 8-9
            f += -kpf * (P + P * ph) * w * e / L       # pressure force
            tq += 0.5 * kn * MU * w * (r0[0] * uij[1] - r0[1] * uij[0]) / L ** 2  # half the couple
        K[:2, col], K[2, col] = f, tq
    Minv = np.diag([1 / (RHO * D * D)] * 2 + [6 / (RHO * D ** 4)])
    w2 = np.sort(np.linalg.eigvals(-Minv @ K).real)
    return np.sqrt(np.maximum(w2[:2], 0)) / k  # S, P


def q4_speeds(epw, ang, consistent):
    h = 1.0
    C = np.array([[LAM + 2 * MU, LAM, 0], [LAM, LAM + 2 * MU, 0], [0, 0, MU]])
    nodes = np.array([[0, 0], [h, 0], [h, h], [0, h]], float)
    Ke = np.zeros((8, 8))
    g = 1 / np.sqrt(3)
    for xi in (-g, g):
        for eta in (-g, g):
            dN = 0.25 * np.array([[-(1 - eta), 1 - eta, 1 + eta, -(1 + eta)],
                                  [-(1 - xi), -(1 + xi), 1 + xi, 1 - xi]])
            J = dN @ nodes
            dNx = np.linalg.solve(J, dN)
            B = np.zeros((3, 8))
            B[0, 0::2], B[1, 1::2] = dNx[0], dNx[1]
            B[2, 0::2], B[2, 1::2] = dNx[1], dNx[0]
            Ke += B.T @ C @ B * np.linalg.det(J)
    k = 2 * np.pi / (epw * h)
    kv = k * np.array([np.cos(ang), np.sin(ang)])
    Dm = np.zeros((2, 2), complex)
    m = 0
    Mab = np.array([[4, 2, 1, 2], [2, 4, 2, 1], [1, 2, 4, 2], [2, 1, 2, 4]]) * RHO * h * h / 36
    for a in range(4):
        for b in range(4):
            ph = np.exp(1j * kv @ (nodes[b] - nodes[a]))
            Dm += Ke[2 * a:2 * a + 2, 2 * b:2 * b + 2] * ph
            m += Mab[a, b] * ph
    if not consistent:
        m = RHO * h * h
    w2 = np.sort(np.linalg.eigvals(Dm / m).real)
    return np.sqrt(w2) / k


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--re", type=float, default=2.1)
    a = ap.parse_args()
    print("# phase speed error %% (S / P) against the continuum, soft ground (Vs %.2f, Vp %.2f m/s)" % (VS, VP))
    print("ppw  angle   MPS re=%.1fD S    P      Q4 lumped S    P      Q4 consistent S    P" % a.re)
    for ppw in (10, 20, 30, 40, 70):
        for deg in (0, 22.5, 45):
            an = np.radians(deg)
            s, p = mps_speeds(ppw, an, a.re)
            ls, lp = q4_speeds(ppw, an, False)
            cs, cp = q4_speeds(ppw, an, True)
            print("%3d  %5.1f   %+8.4f  %+8.4f    %+8.4f  %+8.4f    %+8.4f  %+8.4f" % (
                ppw, deg, 100 * (s / VS - 1), 100 * (p / VP - 1), 100 * (ls / VS - 1), 100 * (lp / VP - 1),
                100 * (cs / VS - 1), 100 * (cp / VP - 1)))


if __name__ == "__main__":
    main()
