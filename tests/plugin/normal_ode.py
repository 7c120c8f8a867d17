# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Head-on collision of two discs under the normal part of the MODEL.md pair law, solved as an ODE
to high accuracy with scipy: the expected restitution of the restitution tests.

Relative coordinate r = |r_i - r_j| along the line of centres (no tangential motion head-on):

    m_eff r'' = F_LJ(r) - gamma_n r',   F_LJ(r) = (48 eps / r) [(sigma/r)^12 - (sigma/r)^6 / 2]

for r < r_c = 2^(1/6) sigma (the force vanishes beyond), m_eff = m_i m_j / (m_i + m_j), or m_i
when j is a fixed (infinitely heavy) disc. Start at r = r_c with r' = -v; the restitution is
e = r'(t_out) / v at the first return to r = r_c. Written from MODEL.md alone, not from plugin/."""

import numpy as np
from scipy.integrate import solve_ivp

CUT = 2.0 ** (1.0 / 6.0)


def lj_force(r, sigma, eps):
    sr6 = (sigma / r) ** 6
    return 48.0 * eps / r * (sr6 * sr6 - 0.5 * sr6)


def restitution(v, sigma, m_eff, eps=1.0, gamma_n=5.0, rtol=1e-11, atol=1e-13, method="DOP853"):
    """Coefficient of restitution (and contact duration) for relative impact speed v > 0."""
    rc = CUT * sigma

    def rhs(t, y):
        r, u = y
        return [u, (lj_force(r, sigma, eps) - gamma_n * u) / m_eff]

    def leave(t, y):
        return y[0] - rc
    leave.terminal = True
    leave.direction = 1.0

    # a harmonic estimate of the contact time bounds the integration span generously
    k = 36.0 * 2.0 ** (2.0 / 3.0) * eps / sigma ** 2
    t_max = 50.0 * np.pi / np.sqrt(k / m_eff) + 10.0 * sigma / v
    # the event fires only on outward crossings (direction +1), so not at the start r = r_c
    sol = solve_ivp(rhs, (0.0, t_max), [rc, -v], method=method, rtol=rtol, atol=atol,
                    events=leave)
    if sol.status != 1 or len(sol.t_events[0]) == 0:
        raise RuntimeError(f"no separation for v = {v}: {sol.message}")
    t_out = sol.t_events[0][0]
    u_out = sol.y_events[0][0][1]
    return u_out / v, t_out


if __name__ == "__main__":
    for v in (0.1, 0.2, 0.5, 1, 2, 4, 8):
        e_pair, t_pair = restitution(v, 0.95, 0.81 / 1.81)
        e_base, t_base = restitution(v, 0.665, 1.0)
        print(f"v={v:5.2f} pair e={e_pair:.10f} t={t_pair:.4f}  base e={e_base:.10f} t={t_base:.4f}")


def verlet_restitution(v, sigma, m_eff, dt, gap, eps=1.0, gamma_n=5.0, max_steps=1_000_000):
    """The same collision integrated as LAMMPS's fix nve/sphere does it (velocity Verlet, forces
    at the new positions with the half-step velocities), starting a distance gap outside the
    cutoff: the discrete scheme, written from its definition, to separate integrator error from
    pair-style error. Returns the restitution."""
    rc = CUT * sigma
    rc_sq = rc * rc

    def force(r, u):
        return lj_force(r, sigma, eps) - gamma_n * u if r * r < rc_sq else 0.0

    r, u = rc + gap, -v
    f = force(r, u)
    touched = False
    for _ in range(max_steps):
        u += 0.5 * dt * f / m_eff
        r += dt * u
        f = force(r, u)
        u += 0.5 * dt * f / m_eff
        touched = touched or r < rc
        if touched and r >= rc and u > 0.0:
            return u / v
    raise RuntimeError(f"no separation for v = {v}, dt = {dt}")
