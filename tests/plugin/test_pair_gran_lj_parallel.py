# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Domain decomposition and newton settings must not change the physics: step-0 forces and
torques by atom id agree to 1e-12 relative for 1 and 2 MPI ranks (split along x and along y),
newton on and off, and short trajectories agree closely."""

import numpy as np
import pytest

from analysis.lammps_files import read_dump
from tests.support import hosts
from tests.support.decks import FORCE_DUMP, HEADER_2D
from tests.support.packing import SETUP, dense_packing

LAYOUTS = [
    (1, "1 1 1", "on"),
    (1, "1 1 1", "off"),
    (2, "2 1 1", "on"),
    (2, "2 1 1", "off"),
    (2, "1 2 1", "on"),
    (2, "1 2 1", "off"),
]


def deck(grid, steps):
    header = HEADER_2D.replace("boundary p p p", "boundary p f p")
    return header + f"processors {grid}\n" + SETUP + f"run {steps}\n" + FORCE_DUMP


def run_layouts(lammps, tmp_path, steps, engine="launcher"):
    results = {}
    for np_, grid, newton in LAYOUTS:
        name = f"np{np_}_{grid.replace(' ', '')}_{newton}"
        (tmp_path / name).mkdir()
        dense_packing(tmp_path / name / "packing.data")
        lammps(
            deck(grid, steps), name=name, variables={"newton": newton}, ranks=np_, engine=engine
        ).check()
        results[(np_, grid, newton)] = read_dump(tmp_path / name / "forces.dump")
    return results


def max_relative(a, b, keys):
    num = max(np.abs(a[k] - b[k]).max() for k in keys)
    den = max(np.abs(a[k]).max() for k in keys)
    return num / den


@pytest.mark.parametrize("engine", hosts.MODES)
def test_step0_forces_independent_of_decomposition_and_newton(lammps, tmp_path, engine):
    res = run_layouts(lammps, tmp_path, 0, engine)
    ref = res[LAYOUTS[0]]
    assert len(ref["id"]) > 500 and np.abs(ref["tqz"]).max() > 0
    for layout, got in res.items():
        assert np.array_equal(got["id"], ref["id"])
        err = max_relative(got, ref, ["fx", "fy", "tqz"])
        assert err <= 1e-12, f"{layout}: relative force/torque difference {err:.2e}"


def test_short_trajectory_independent_of_decomposition(lammps, tmp_path):
    """50 steps with reneighboring and atoms crossing subdomains; chaos has not set in yet."""
    res = run_layouts(lammps, tmp_path, 50)
    ref = res[LAYOUTS[0]]
    for layout, got in res.items():
        err = max_relative(got, ref, ["x", "y", "vx", "vy", "omegaz"])
        assert err <= 1e-8, f"{layout}: trajectories differ by {err:.2e} after 50 steps"


@pytest.mark.parametrize("plugin", hosts.PLUGIN_MODES)
@pytest.mark.parametrize("np_", [1, 2])
def test_plugin_mode_matches_launcher_mode(lammps, tmp_path, np_, plugin):
    """Every host, also another LAMMPS version, integrates the same state to the same trajectory."""
    out = {}
    for engine in ("launcher", plugin):
        (tmp_path / engine).mkdir()
        dense_packing(tmp_path / engine / "packing.data")
        lammps(
            deck("2 1 1" if np_ == 2 else "1 1 1", 20),
            name=engine,
            engine=engine,
            ranks=np_,
            variables={"newton": "on"},
        ).check()
        out[engine] = read_dump(tmp_path / engine / "forces.dump")
    assert max_relative(out[plugin], out["launcher"], ["x", "y", "fx", "fy", "tqz"]) <= 1e-13
