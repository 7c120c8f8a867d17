# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The physics of the docs/model.md contact written independently of both engines: the LJ pair law,
the head-on collision and the damped creep as high-accuracy ODEs, velocity Verlet of one
contact, the energy of a configuration, and linear stability bounds of the time step.

Units are docs/model.md's: grain mass m = d^2, disk moment of inertia m d^2 / 8; a pair's sigma is
the sum of the radii, r_c = 2^(1/6) sigma. The normal law along the line of centres is

    m_eff r'' = F_LJ(r) - gamma_n r'   for r < r_c (no force beyond),
    F_LJ(r) = (48 eps / r) [(sigma/r)^12 - (sigma/r)^6 / 2],

with m_eff = m_i m_j / (m_i + m_j), or m_i when j is a fixed (infinitely heavy) base disk."""

import math

import numpy as np

from analysis import parameters

CUT = 2.0 ** (1.0 / 6.0)  # r_c / sigma
GAMMA_N = parameters.defaults()["gamma_n"]  # the deck's normal damping, where none is given


def lj_energy(r, sigma, eps=1.0):
    """Shifted LJ energy, zero at the cutoff (the WCA form of docs/model.md)."""
    sr6 = (sigma / r) ** 6
    return 4.0 * eps * (sr6 * sr6 - sr6) + eps


def lj_force(r, sigma, eps=1.0):
    """-U'(r), positive when repulsive."""
    sr6 = (sigma / r) ** 6
    return 48.0 * eps / r * (sr6 * sr6 - 0.5 * sr6)


def lj_curvature(r, sigma, eps=1.0):
    """U''(r), the stiffness of the contact along the line of centres."""
    return 4.0 * eps * (156.0 * sigma**12 / r**14 - 42.0 * sigma**6 / r**8)


# ------------------------------------------------------------------------------------------
# one contact as an ODE


def restitution(v, sigma, m_eff, eps=1.0, gamma_n=GAMMA_N, rtol=1e-11, atol=1e-13, method="DOP853"):
    """Coefficient of restitution e = r'(t_out) / v (and the contact duration t_out) of a head-on
    collision at relative speed v > 0: start at r = r_c with r' = -v, stop at the first outward
    crossing of r_c."""
    rc = CUT * sigma

    def rhs(t, y):
        r, u = y
        return [u, (lj_force(r, sigma, eps) - gamma_n * u) / m_eff]

    def leave(t, y):
        return y[0] - rc

    leave.terminal = True
    leave.direction = 1.0

    from scipy.integrate import solve_ivp

    # a harmonic estimate of the contact time bounds the integration span generously
    k = 36.0 * 2.0 ** (2.0 / 3.0) * eps / sigma**2
    t_max = 50.0 * np.pi / np.sqrt(k / m_eff) + 10.0 * sigma / v
    # the event fires only on outward crossings (direction +1), so not at the start r = r_c
    sol = solve_ivp(rhs, (0.0, t_max), [rc, -v], method=method, rtol=rtol, atol=atol, events=leave)
    if sol.status != 1 or len(sol.t_events[0]) == 0:
        raise RuntimeError(f"no separation for v = {v}: {sol.message}")
    return sol.y_events[0][0][1] / v, sol.t_events[0][0]


def verlet_restitution(v, sigma, m_eff, dt, gap, eps=1.0, gamma_n=GAMMA_N, max_steps=1_000_000):
    """The same collision integrated as fix nve/sphere does it (velocity Verlet, forces at the
    new positions with the half-step velocities), starting a distance gap outside the cutoff:
    the discrete scheme written from its definition, which separates integrator error from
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


def creep_ode(r0, sigma, m_eff, gamma_n, t_end, eps=1.0):
    """(r, r') at t_end of the normal law from rest at r0, the overdamped opening of a contact
    at large gamma_n: Radau at rtol 1e-11, cross-checked with DOP853."""
    from scipy.integrate import solve_ivp

    rc = CUT * sigma

    def rhs(t, y):
        f = lj_force(y[0], sigma, eps) - gamma_n * y[1] if y[0] < rc else 0.0
        return [y[1], f / m_eff]

    out = []
    for method in ("Radau", "DOP853"):
        sol = solve_ivp(rhs, (0.0, t_end), [r0, 0.0], method=method, rtol=1e-11, atol=1e-13)
        if sol.status != 0:
            raise RuntimeError(f"creep ODE failed: {sol.message}")
        out.append((sol.y[0, -1], sol.y[1, -1]))
    if abs(out[0][0] - out[1][0]) > 1e-8 * sigma:
        raise RuntimeError(f"creep ODE solvers disagree: {out}")
    return out[0]


# ------------------------------------------------------------------------------------------
# linear stability of velocity Verlet with the damping at the half-step velocity


def linear_limit(lam_d, lam_k):
    """Largest dt with lam_k dt^2 + 2 lam_d dt < 4, for the damping rate lam_d = gamma_n / m_eff
    and the stiffness rate lam_k = k / m_eff of one mode (exact for a single contact)."""
    lam_k = max(lam_k, 0.0)
    if lam_k <= 0.0:
        return 2.0 / lam_d if lam_d > 0 else math.inf
    return (-lam_d + math.sqrt(lam_d * lam_d + 4.0 * lam_k)) / lam_k


def two_body_limit(m_eff, sigma, gamma_n, eps=1.0):
    """The linear limit of one contact at r = sigma (stiffness U''(sigma) = 456 eps / sigma^2).
    The contact softens as it opens, so its true limit lies between this and 2 m_eff / gamma_n."""
    return linear_limit(gamma_n / m_eff, lj_curvature(sigma, sigma, eps) / m_eff)


# ------------------------------------------------------------------------------------------
# a configuration: frames are dicts of arrays (id, type, radius, x, y, vx, vy, omegaz);
# type 1 are grains, type 2 base disks (fixed); x is periodic with the given width


def contact_pairs(frame, width):
    """Pairs (i, j, dx, dy, r, sigma_ij) within the cutoff, base-base excluded."""
    from scipy.spatial import cKDTree

    x = np.mod(frame["x"], width)
    x[x >= width] -= width  # np.mod(-1e-17, L) == L
    y = frame["y"] - frame["y"].min()
    ybox = 2.0 * (y.max() + 10.0)
    tree = cKDTree(np.c_[x, y], boxsize=[width, ybox])
    reach = CUT * 2.0 * frame["radius"].max()
    pairs = tree.query_pairs(reach, output_type="ndarray")
    if len(pairs) == 0:
        return (np.zeros(0, int),) * 2 + (np.zeros(0),) * 4
    i, j = pairs[:, 0], pairs[:, 1]
    grain = frame["type"] == 1
    keep = grain[i] | grain[j]
    i, j = i[keep], j[keep]
    dx = x[i] - x[j]
    dx -= width * np.round(dx / width)
    dy = frame["y"][i] - frame["y"][j]
    r = np.hypot(dx, dy)
    sigma = frame["radius"][i] + frame["radius"][j]
    inside = r < CUT * sigma
    return i[inside], j[inside], dx[inside], dy[inside], r[inside], sigma[inside]


def total_energy(frame, width, g, eps=1.0):
    """(E, KE): E = sum over grains of m v^2/2 + I omega^2/2 + m g y, plus the shifted LJ energy
    of every grain-grain and grain-base pair within the cutoff."""
    grain = frame["type"] == 1
    d = 2.0 * frame["radius"][grain]
    m = d * d
    ke = 0.5 * np.sum(m * (frame["vx"][grain] ** 2 + frame["vy"][grain] ** 2)) + 0.5 * np.sum(
        m * d * d / 8.0 * frame["omegaz"][grain] ** 2
    )
    pe_g = np.sum(m * g * frame["y"][grain])
    _, _, _, _, r, sigma = contact_pairs(frame, width)
    return ke + pe_g + float(np.sum(lj_energy(r, sigma, eps))), ke


def network_rates(frame, width, gamma_n, eps=1.0):
    """(lambda_D, lambda_K): the largest eigenvalues of M^-1/2 D M^-1/2 (normal damping) and of
    M^-1/2 K M^-1/2 (LJ Hessian) of the grains' contact network, base disks fixed, translation
    only. A grain touching several others damps faster than an isolated pair: a ring of equal
    touching grains has lambda_D = 4 gamma_n / m = 2 gamma_n / m_eff."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.linalg import eigsh

    grain = frame["type"] == 1
    index = -np.ones(len(grain), int)
    index[grain] = np.arange(int(grain.sum()))
    ng = int(grain.sum())
    i, j, dx, dy, r, sigma = contact_pairs(frame, width)
    if len(r) == 0:
        return 0.0, 0.0
    n = np.stack([dx / r, dy / r], axis=1)
    nn = n[:, :, None] * n[:, None, :]
    eye = np.eye(2)[None]
    hess = lj_curvature(r, sigma, eps)[:, None, None] * nn + (-lj_force(r, sigma, eps) / r)[
        :, None, None
    ] * (eye - nn)
    damp = gamma_n * nn
    minv = 1.0 / np.sqrt((2.0 * frame["radius"][grain]) ** 2)

    def assemble(blocks):
        rows, cols, vals = [], [], []
        for a, b, sign in ((i, i, 1.0), (j, j, 1.0), (i, j, -1.0), (j, i, -1.0)):
            ia, ib = index[a], index[b]
            ok = (ia >= 0) & (ib >= 0)
            for p in range(2):
                for q in range(2):
                    rows.append(2 * ia[ok] + p)
                    cols.append(2 * ib[ok] + q)
                    vals.append(sign * blocks[ok, p, q] * minv[ia[ok]] * minv[ib[ok]])
        mat = coo_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
            shape=(2 * ng, 2 * ng),
        ).tocsr()
        if 2 * ng <= 1200:
            return float(np.linalg.eigvalsh(mat.toarray())[-1])
        return float(eigsh(mat, k=1, which="LA", return_eigenvectors=False, tol=1e-6)[0])

    lam_d = assemble(damp) if gamma_n > 0 else 0.0
    return lam_d, assemble(hess)
