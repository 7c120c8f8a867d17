# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Impact cases: a grain of the largest diameter (d = 1, m = 1) hitting a fixed base disk head on at speed v, no gravity,
judged by its restitution against the high-accuracy ODE of the normal law. The entry into the
cutoff falls at evenly spread phases of a step, one pair per phase, so that the error is the
step's and not the arbitrary start gap's."""

import math

import numpy as np

from analysis import contact_physics as physics
from analysis import parameters
from analysis.stability.families.base import Family
from analysis.stability.families.bodies import BOX_X, D_BASE, ROW, run_bodies
from analysis.stability.outcome import record_ending

D_GRAIN = parameters.defaults()["dmax"]
COEFFS = tuple(parameters.defaults()[k] for k in ("gamma_n", "gamma_s", "mu"))  # the paper's
SIGMA = 0.5 * (D_GRAIN + D_BASE)


def impact_layout(v, dt, phases):
    """Grains at speed v towards fixed base disks, one pair per row, entry into the cutoff at
    phase (k + 1/2)/phases of a step."""
    atoms = []
    for k in range(phases):
        gap = 1e-3 + (k + 0.5) / phases * v * dt
        y = ROW * (k + 0.5)
        x0 = 0.5 * BOX_X
        atoms.append(
            dict(id=2 * k + 1, type=1, d=D_GRAIN, x=x0 - physics.CUT * SIGMA - gap, y=y, vx=v)
        )
        atoms.append(dict(id=2 * k + 2, type=2, d=D_BASE, x=x0, y=y))
    return (0.0, BOX_X, 0.0, ROW * phases), atoms


class Impact(Family):
    name = "impact"
    tolerance = 0.03
    measure = "|<e> - e_ode| / e_ode, restitution on a base disk (entry-phase mean)"

    def prepare(self, case_dir, dts):
        v, gamma_n, eps = self.case.params["v"], COEFFS[0], parameters.defaults()["eps"]
        e, t = physics.restitution(v, SIGMA, D_GRAIN**2, eps, gamma_n)
        e2, _ = physics.restitution(v, SIGMA, D_GRAIN**2, eps, gamma_n, method="Radau")
        if abs(e - e2) > 1e-8:
            raise RuntimeError(f"ODE solvers disagree for {self.case.name}: {e} vs {e2}")
        self.e_ode, self.t_contact = e, t

    def run_point(self, dt, run_dir):
        """error: |<e> - e_ode| / e_ode over the entry phases; error2: the worst single phase. A
        finished run in which a pair comes back with e >= 1 (the damped collision created
        energy: the step does not resolve the contact) is diverged."""
        v, phases = self.case.params["v"], self.settings.impact_phases
        box, atoms = impact_layout(v, dt, phases)
        run_time = 2.0 * self.t_contact + 0.1  # approach <= ~1 step, exit well separated
        steps = max(2, int(math.ceil(run_time / dt)))
        point = self.point(dt, run_dir)
        run, state = run_bodies(
            self.engine, run_dir, dt, steps, atoms, box, COEFFS, self.settings.timeout
        )
        record_ending(point, run)
        if not point.finished:
            return point
        if state is None:
            point.diverged("exit 0 but no final state")
            return point
        ids = {int(i): n for n, i in enumerate(state["id"])}
        e = []
        for k in range(phases):
            gi, bi = ids.get(2 * k + 1), ids.get(2 * k + 2)
            if gi is None or bi is None:
                point.diverged(f"exit 0 but the pair of phase {k} is missing")
                return point
            sep = state["x"][bi] - state["x"][gi]
            sep -= BOX_X * np.round(sep / BOX_X)
            vx = state["vx"][gi]
            if not (np.isfinite(vx) and abs(sep) > physics.CUT * SIGMA and vx < 0.0):
                point.diverged(
                    f"exit 0 but phase {k} did not rebound (separation {sep:.4g}, vx {vx:.4g})"
                )
                return point
            e.append(-vx / v)
        e = np.array(e)
        point.error = float(abs(e.mean() - self.e_ode) / self.e_ode)
        point.error2 = float(np.max(np.abs(e - self.e_ode)) / self.e_ode)
        if not (point.error2 < 1.0 and e.max() < 1.0):
            point.diverged(
                f"exit 0 but restitution up to {e.max():.4g} (phases "
                f"{', '.join(f'{x:.3g}' for x in e)}) vs ODE {self.e_ode:.4f}"
            )
        return point
