# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""gran/lj carries only the terms its coefficients need (a variant of the law, chosen at init),
and each variant has the physics of its coefficients, on every host: with gamma_n = 0 the normal
force is the bare LJ repulsion whatever the approach speed, with gamma_n > 0 it is that plus
-gamma_n v_n; with gamma_s = 0 or mu = 0 there is no tangential force and no torque, so no spin
appears or changes over a run; with both > 0 the friction is capped at mu |F_n|, opposes the
slip, and turns the grains. (Every variant's forces against the independent model, on every
engine: tests/engines/test_golden_contacts.py.)"""

import numpy as np
import pytest

from analysis.lammps_files import read_dump, write_sphere_data
from tests.support import contact_model, hosts
from tests.support.decks import HEADER_2D
from tests.support.pairs import BOX, pair_configurations, place

# (eps, gamma_n, gamma_s, mu): each switches the normal damping and the tangential term on or off
VARIANTS = {
    "full": (1.0, 5.0, 5.0, 0.5),
    "no_rotation": (1.0, 5.0, 0.0, 0.5),
    "frictionless": (1.0, 5.0, 5.0, 0.0),
    "undamped": (1.0, 0.0, 5.0, 0.5),
    "conservative": (1.0, 0.0, 0.0, 0.0),
}
STEPS = 50
DUMP = (
    "write_dump all custom {name}.dump id x y vx vy omegaz fx fy tqz "
    "modify format float %.17g sort id\n"
)


def run_pairs(lammps, tmp_path, engine, coeffs):
    """The golden pairs at step 0 (forces and torques) and after STEPS steps of nve/sphere."""
    configs = pair_configurations(seed=3)
    atoms, pairs = place(configs)
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    write_sphere_data(run_dir / "pairs.data", (0.0, BOX, 0.0, BOX), atoms, ntypes=2)
    lammps(
        HEADER_2D
        + "read_data pairs.data\npair_style gran/lj\n"
        + f"pair_coeff * * {' '.join(map(str, coeffs))}\n"
        + "fix move all nve/sphere disc\nfix two all enforce2d\ntimestep 0.001\nrun 0\n"
        + DUMP.format(name="start")
        + f"run {STEPS}\n"
        + DUMP.format(name="end"),
        variables={"newton": "on"},
        engine=engine,
    ).check()
    return configs, pairs, read_dump(run_dir / "start.dump"), read_dump(run_dir / "end.dump")


@pytest.mark.parametrize("engine", hosts.MODES)
@pytest.mark.parametrize("variant", list(VARIANTS))
def test_each_variant_has_the_physics_of_its_coefficients(lammps, tmp_path, engine, variant):
    eps, gamma_n, gamma_s, mu = coeffs = VARIANTS[variant]
    configs, pairs, start, end = run_pairs(lammps, tmp_path, engine, coeffs)
    damped, tangential = gamma_n > 0, gamma_s > 0 and mu > 0
    damping_seen = friction_seen = 0
    for k, (c, (xi, xj)) in enumerate(zip(configs, pairs)):
        i, j = 2 * k, 2 * k + 1
        f = np.array([start["fx"][i], start["fy"][i]])
        r = np.linalg.norm(xi - xj)
        n = (xi - xj) / r
        s = np.array([-n[1], n[0]])
        repulsion = contact_model.contact(xi, xj, (0, 0), (0, 0), 0, 0, *c["d"], eps, 0, 0, 0)[0]
        v_n = np.subtract(*c["v"]).dot(n)
        scale = np.linalg.norm(f)
        assert scale > 0, f"pair {k} is not in contact"
        normal, friction = f.dot(n), f.dot(s)
        if damped:
            assert abs(normal - repulsion.dot(n) + gamma_n * v_n) <= 1e-10 * scale, k
            damping_seen += abs(gamma_n * v_n) > 1e-3 * scale
        else:  # the bare repulsion, whatever the approach speed
            assert abs(normal - repulsion.dot(n)) <= 1e-10 * scale, (k, v_n)
        torques = (start["tqz"][i], start["tqz"][j])
        if tangential:
            ai = r * c["d"][0] / sum(c["d"])  # the contact arms
            slip = np.subtract(*c["v"]).dot(s) - (ai * c["w"][0] + (r - ai) * c["w"][1])
            assert abs(friction) <= mu * abs(normal) * (1 + 1e-12), k
            assert friction * slip <= 0, f"pair {k}: friction along the slip"
            friction_seen += torques[0] != 0.0 and torques[1] != 0.0
        else:
            assert torques == (0.0, 0.0), (k, torques)
            assert abs(friction) <= 1e-14 * scale, (k, friction)
    if tangential:
        assert friction_seen >= 20, friction_seen
        assert np.count_nonzero(end["omegaz"] != start["omegaz"]) >= 20
    else:  # no torque at any step: every spin stays what it was, to the last bit
        assert np.count_nonzero(start["omegaz"]) >= 20
        assert np.array_equal(end["omegaz"], start["omegaz"])
        assert np.all(end["tqz"] == 0.0)
    if damped:
        assert damping_seen >= 10, damping_seen
