# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The contact law of docs/model.md written again, independently of plugin/, in plain numpy: the
expected values of the golden-contact tests."""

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


def energy(r, di, dj, eps):
    sigma = 0.5 * (di + dj)
    if r >= CUT * sigma:
        return 0.0
    return 4.0 * eps * ((sigma / r) ** 12 - (sigma / r) ** 6) + eps
