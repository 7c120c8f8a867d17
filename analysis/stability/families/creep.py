# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Creep cases, the two-body damping limit: a free pair of the extreme diameters (d = 1.0 + 0.9) or
the smallest grain (d = 0.9) on a fixed base disk, at rest in contact at r = sigma_ij, no gravity, large gamma_n: the contact creeps
open, overdamped, for tens of tau. Judged against a Radau solution of the same ODE at T; the
predicted limit is the half-step damping bound gamma_n dt / m_eff < 2, lowered by the stiffness."""

import numpy as np

from analysis import contact_physics as physics
from analysis import parameters
from analysis.stability.families.base import Family
from analysis.stability.families.bodies import BOX_X, D_BASE, ROW, run_bodies
from analysis.stability.outcome import record_ending

D_PAIR = (parameters.defaults()["dmax"], parameters.defaults()["dmin"])
M_EFF_PAIR = D_PAIR[0] ** 2 * D_PAIR[1] ** 2 / (D_PAIR[0] ** 2 + D_PAIR[1] ** 2)  # 0.4475
D_ON_BASE = D_PAIR[1]
M_EFF_BASE = D_ON_BASE**2  # 0.81


def creep_bodies(body):
    """(diameters, m_eff, sigma_ij, second body fixed?) of body 'pair' or 'base'."""
    if body == "pair":
        return D_PAIR, M_EFF_PAIR, 0.5 * sum(D_PAIR), False
    return (D_ON_BASE, D_BASE), M_EFF_BASE, 0.5 * (D_ON_BASE + D_BASE), True


def creep_atoms(body):
    """The two bodies at rest in contact, r = sigma_ij; a free pair with its centre of mass at
    the middle of the box."""
    (d1, d2), _, sigma, fixed = creep_bodies(body)
    x0, y0 = 0.5 * BOX_X, 0.5 * ROW
    if fixed:
        return [dict(id=1, type=1, d=d1, x=x0 - sigma, y=y0), dict(id=2, type=2, d=d2, x=x0, y=y0)]
    m1, m2 = d1 * d1, d2 * d2
    return [
        dict(id=1, type=1, d=d1, x=x0 - sigma * m2 / (m1 + m2), y=y0),
        dict(id=2, type=1, d=d2, x=x0 + sigma * m1 / (m1 + m2), y=y0),
    ]


class Creep(Family):
    name = "creep"
    tolerance = 1e-3
    measure = "|r(T) - r_ode(T)| / sigma_ij, damped contact creeping open, T = 2 tau"

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.body, self.gamma_n = self.case.params["body"], self.case.params["gamma_n"]
        _, self.m_eff, self.sigma, _ = creep_bodies(self.body)

    def steps(self, dt):
        return max(1, int(round(self.settings.creep_time / dt)))

    def dt_used(self, dt):
        return self.settings.creep_time / self.steps(dt)  # T is exact at every dt

    def prepare(self, case_dir, dts):
        self.ode = physics.creep_ode(
            self.sigma, self.sigma, self.m_eff, self.gamma_n, self.settings.creep_time
        )

    def run_point(self, dt, run_dir):
        """error: |r(T) - r_ode(T)| / sigma_ij; error2: |r'(T) - r'_ode(T)|."""
        point = self.point(dt, run_dir)
        run, state = run_bodies(
            self.engine,
            run_dir,
            point.dt_used,
            self.steps(dt),
            creep_atoms(self.body),
            (0.0, BOX_X, 0.0, ROW),
            (self.gamma_n, 0.0, 0.0),
            self.settings.timeout,
        )
        record_ending(point, run)
        if not point.finished:
            return point
        if state is None or len(state["x"]) != 2:
            point.diverged("exit 0 but no final state")
            return point
        r = state["x"][1] - state["x"][0]
        r -= BOX_X * np.round(r / BOX_X)
        r_ode, v_ode = self.ode
        point.error = float(abs(r - r_ode) / self.sigma) if np.isfinite(r) else float("inf")
        point.error2 = float(abs(state["vx"][1] - state["vx"][0] - v_ode))
        if not point.error < 0.1:
            point.diverged(
                f"exit 0 but the contact is at r = {r:.6g} instead of {r_ode:.6g} "
                "(the engine did not stop a diverging contact)"
            )
        return point

    def predictions(self):
        return {
            "two_body": 2.0 * self.m_eff / self.gamma_n,
            "two_body_at_contact": physics.two_body_limit(self.m_eff, self.sigma, self.gamma_n),
        }
