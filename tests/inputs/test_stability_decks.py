# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The stability suite's decks (inputs/stability/) on their own: the isolated-bodies deck moves a
free grain ballistically (no gravity, no contact: x(t) = x0 + v t exactly, to round-off) and
leaves a fixed base disk where it is; a head-on impact on a base disk comes back with the
restitution of the normal law's ODE; both decks refuse bad values of their own variables with an
ERROR naming the variable."""

import pytest

from analysis import contact_physics, engines
from analysis.lammps_files import read_dump, write_sphere_data

DECKS = engines.INPUTS / "stability"
BOX = (0.0, 40.0, 0.0, 6.0)


def run_bodies(cwd, atoms, **variables):
    write_sphere_data(cwd / "bodies.data", BOX, atoms)
    return engines.get("launcher").run_deck(
        DECKS / "bodies.lmp",
        cwd,
        dict(dict(inputs=engines.INPUTS, out=cwd), **variables),
        timeout=120,
    )


def test_free_flight_and_a_fixed_disk(tmp_path):
    atoms = [
        dict(id=1, type=1, d=1.0, x=5.0, y=1.5, vx=2.0, vy=0.5),
        dict(id=2, type=2, d=0.33, x=30.0, y=4.5),
    ]
    run_bodies(tmp_path, atoms, dt=0.01, run_steps=300).check()
    d = read_dump(tmp_path / "final.dump")
    assert d["x"][0] == pytest.approx(5.0 + 2.0 * 3.0, abs=1e-12)
    assert d["y"][0] == pytest.approx(1.5 + 0.5 * 3.0, abs=1e-12)
    assert (d["x"][1], d["y"][1], d["vx"][1]) == (30.0, 4.5, 0.0)


def test_impact_restitution(tmp_path):
    """v = 2 onto a base disk d = 0.33 at dt = 0.00125: within 1 % of the ODE (the O(dt) bias of
    the half-step damping is gamma_n dt / (2 m) = 0.3 %)."""
    sigma = 0.5 * (1.0 + 0.33)
    atoms = [
        dict(id=1, type=1, d=1.0, x=20.0 - contact_physics.CUT * sigma - 1e-3, y=3.0, vx=2.0),
        dict(id=2, type=2, d=0.33, x=20.0, y=3.0),
    ]
    run_bodies(tmp_path, atoms, dt=0.00125, run_steps=400).check()
    e = -read_dump(tmp_path / "final.dump")["vx"][0] / 2.0
    e_ode, _ = contact_physics.restitution(2.0, sigma, 1.0)
    assert e == pytest.approx(e_ode, rel=0.01)


@pytest.mark.parametrize(
    "deck, name, value",
    [
        ("bodies.lmp", "run_steps", 0),
        ("bodies.lmp", "data", "no_such_file.data"),
        ("energy.lmp", "sample_every", 0),
    ],
)
def test_bad_variable_is_refused(tmp_path, deck, name, value):
    run = engines.get("launcher").run_deck(
        DECKS / deck,
        tmp_path,
        {"inputs": engines.INPUTS, "out": tmp_path, name: value},
        timeout=120,
    )
    print(run.output[-600:])
    assert run.returncode != 0 and run.ending.kind == "error"
    assert name in run.ending.message, run.ending.message
