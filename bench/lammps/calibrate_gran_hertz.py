#!/usr/bin/python3
"""Map the paper's contact parameters (docs/physics.md sections 2-3) onto LAMMPS
pair_style gran/hertz/history and fix wall/gran hertz/history.

LAMMPS (pair_gran_hertz_history.cpp, fix_wall_gran.cpp), overlap delta, normal
relative velocity v_n, tangential slip v_t, accumulated shear displacement s_t:

    F_n = sqrt(R_eff delta) * (kn delta - m_eff gamman v_n)
    F_t = -sqrt(R_eff delta) * (kt s_t + m_eff gammat v_t),  |F_t| <= xmu |F_n|
    particle-particle: R_eff = R_i R_j/(R_i+R_j), m_eff = m_i m_j/(m_i+m_j)
    particle-wall:     R_eff = R_i,               m_eff = m_i

Paper / docs/physics.md (Hertz + Tsuji dashpot + Mindlin tangential):

    F_n = (4/3) E* sqrt(R*) delta^{3/2} + alpha_n sqrt(m* k_n) delta^{1/4} v_n
    k_t = 8 G* sqrt(R* delta)

Springs map exactly:  kn = (4/3) E*,  kt = 8 G*  (pressure units, Pa), with
E* = E/(2(1-nu^2)), G* = G/(2(2-nu)), same for the walls (walls = particle material,
and LAMMPS uses the same E*-like kn against a wall, which is what docs/physics.md section 3 asks).

The dashpots do NOT map exactly: LAMMPS damps with sqrt(R delta) ~ delta^{1/2},
Tsuji with delta^{1/4}, so in LAMMPS e depends on impact speed. We pick gamman so that
e = 0.972 (alpha_n = 0.02, docs/physics.md 2.2) at the reference impact speed 0.5 m/s, separately
for particle-particle and particle-wall (different m_eff, R_eff), and print e(v).
gammat: matched to alpha_t = 1e-4 at the overlap delta_max of a 0.5 m/s impact
(negligible either way).

Usage: calibrate_gran_hertz.py [e_target] [v_ref] [E]   (prints 'key value' lines)
(E other than 1.2e8 only for the soft settling stage of in.pack_and_settle.)
"""
import math
import sys

E = float(sys.argv[3]) if len(sys.argv) > 3 else 1.2e8
NU, D, RHO = 0.33, 1.2e-3, 900.0
ALPHA_T = 1.0e-4
R = D / 2
M = RHO * math.pi * D ** 3 / 6
ES = E / (2 * (1 - NU ** 2))
G = E / (2 * (1 + NU))
GS = G / (2 * (2 - NU))
KN = 4.0 / 3.0 * ES
KT = 8.0 * GS


def restitution(gam, meff, reff, v0, kn=KN):
    """RK4 of meff d'' = -sqrt(reff d)(kn d + meff gam d'); returns (e, contact time)."""
    def acc(x, v):
        return -math.sqrt(reff * max(x, 0.0)) * (kn * x + meff * gam * v) / meff
    tc = 2.868 * (meff ** 2 / (reff * KN ** 2 * v0)) ** 0.2
    h = tc / 4000.0
    x, v, t = 0.0, v0, 0.0
    while True:
        k1x, k1v = v, acc(x, v)
        k2x, k2v = v + h / 2 * k1v, acc(x + h / 2 * k1x, v + h / 2 * k1v)
        k3x, k3v = v + h / 2 * k2v, acc(x + h / 2 * k2x, v + h / 2 * k2v)
        k4x, k4v = v + h * k3v, acc(x + h * k3x, v + h * k3v)
        x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        t += h
        if x <= 0.0:
            return -v / v0, t
        if t > 20 * tc:          # overdamped: never separates
            return 0.0, t


def solve_gamman(target, meff, reff, v0):
    lo, hi = 0.0, 1e11
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if restitution(mid, meff, reff, v0)[0] > target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def gammat_equiv(meff, reff, v0):
    dmax = (15 * meff * v0 ** 2 / (16 * ES * math.sqrt(reff))) ** 0.4
    ktp = KT * math.sqrt(reff)
    return ALPHA_T * math.sqrt(meff * ktp) * dmax ** 0.25 / (meff * math.sqrt(reff * dmax))


def main():
    target = float(sys.argv[1]) if len(sys.argv) > 1 else 0.972
    vref = float(sys.argv[2]) if len(sys.argv) > 2 else 0.5
    gpp = solve_gamman(target, M / 2, R / 2, vref)
    gpw = solve_gamman(target, M, R, vref)
    print("kn %.6e" % KN)
    print("kt %.6e" % KT)
    print("gamman_pp %.6e" % gpp)
    print("gamman_pw %.6e" % gpw)
    print("gammat_pp %.6e" % gammat_equiv(M / 2, R / 2, vref))
    print("gammat_pw %.6e" % gammat_equiv(M, R, vref))
    for v in (0.1, 0.5, 2.0):
        epp, tpp = restitution(gpp, M / 2, R / 2, v)
        epw, _ = restitution(gpw, M, R, v)
        print("# v=%.1f m/s: e_pp=%.4f e_pw=%.4f t_c,pp=%.1f us" % (v, epp, epw, tpp * 1e6))


if __name__ == "__main__":
    main()
