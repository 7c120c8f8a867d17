# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The contact law of docs/model.md written again, independently of plugin/ and reference/, in
plain numpy, for disks in the plane and for spheres in 3D (with the cell's walls and base rods):
the expected values of the golden-contact tests."""

import numpy as np

CUT = 2.0 ** (1.0 / 6.0)


def contact(xi, xj, vi, vj, wi, wj, di, dj, eps, gamma_n, gamma_s, mu, arms="contact"):
    """Force on i (2-vector), torque on i, torque on j, for one pair. Zero beyond the cutoff."""
    rij = np.asarray(xi, float) - np.asarray(xj, float)
    r = np.hypot(*rij)
    sigma = 0.5 * (di + dj)
    if r >= CUT * sigma:
        return np.zeros(2), 0.0, 0.0
    n = rij / r
    s = np.array([-n[1], n[0]])
    vij = np.asarray(vi, float) - np.asarray(vj, float)
    f_rep = 48.0 * eps / r * ((sigma / r) ** 12 - 0.5 * (sigma / r) ** 6)
    f_damp = -gamma_n * vij.dot(n)
    f_normal = f_rep + f_damp
    if arms == "contact":
        ai = r * di / (di + dj)
        aj = r - ai
    else:
        ai, aj = di / 2, dj / 2
    vs = vij.dot(s) - (ai * wi + aj * wj)
    F = -np.sign(vs) * min(mu * abs(f_normal), gamma_s * abs(vs))
    return f_normal * n + F * s, -ai * F, -aj * F


def contact3d(xi, xj, vi, vj, wi, wj, di, dj, eps, gamma_n, gamma_s, mu, arms="contact"):
    """Force on i, torque on i, torque on j (3-vectors) for one pair of spheres: the normal law
    of contact(), and a tangential force against the slip of the two spheres' material points at
    the contact point, capped at mu |f_normal|; each torque is (contact point - centre) x the
    force on that sphere. Zero beyond the cutoff."""
    xi, xj, vi, vj, wi, wj = (np.asarray(a, float) for a in (xi, xj, vi, vj, wi, wj))
    rij = xi - xj
    r = np.sqrt(rij @ rij)
    sigma = 0.5 * (di + dj)
    zero = np.zeros(3)
    if r >= CUT * sigma:
        return zero, zero, zero
    n = rij / r
    f_normal = 48.0 * eps / r * ((sigma / r) ** 12 - 0.5 * (sigma / r) ** 6) - gamma_n * (
        (vi - vj) @ n
    )
    if arms == "contact":
        ai = r * di / (di + dj)
        aj = r - ai
    else:
        ai, aj = di / 2, dj / 2
    lever_i, lever_j = -ai * n, aj * n  # contact point minus each centre
    u = (vi + np.cross(wi, lever_i)) - (vj + np.cross(wj, lever_j))
    slip = u - (u @ n) * n
    speed = np.sqrt(slip @ slip)
    f_t = zero if speed == 0 else -min(mu * abs(f_normal), gamma_s * speed) * slip / speed
    return f_normal * n + f_t, np.cross(lever_i, f_t), np.cross(lever_j, -f_t)


def wall3d(xi, vi, wi, di, z_wall, v_wall, eps, gamma_n, gamma_s_w, mu_w, arms="contact"):
    """Force and torque on a sphere from the flat wall z = z_wall of the cell: the law of
    contact3d() with a grain of diameter 0 at the foot of the sphere's perpendicular on the wall,
    moving with v_wall and not rotating."""
    foot = np.array([xi[0], xi[1], z_wall], float)
    f, tau_i, _ = contact3d(
        xi, foot, vi, v_wall, wi, np.zeros(3), di, 0.0, eps, gamma_n, gamma_s_w, mu_w, arms
    )
    return f, tau_i


def rod3d(xi, vi, wi, di, rod_xy, v_rod, d_rod, eps, gamma_n, gamma_s, mu, arms="contact"):
    """Force and torque on a sphere from a base rod (a cylinder along z through rod_xy, diameter
    d_rod): the law of contact3d() with a base disk at the closest point of the rod's axis, moving
    with v_rod and not rotating."""
    axis = np.array([rod_xy[0], rod_xy[1], xi[2]], float)
    f, tau_i, _ = contact3d(
        xi, axis, vi, v_rod, wi, np.zeros(3), di, d_rod, eps, gamma_n, gamma_s, mu, arms
    )
    return f, tau_i


def energy(r, di, dj, eps):
    sigma = 0.5 * (di + dj)
    if r >= CUT * sigma:
        return 0.0
    return 4.0 * eps * ((sigma / r) ** 12 - (sigma / r) ** 6) + eps
