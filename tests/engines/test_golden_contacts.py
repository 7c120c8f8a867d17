# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Golden contacts on every engine (launcher, each PLUGIN host, the kernel): forces and torques
of the same isolated pairs after 'run 0' / --steps=0, against the independent numpy model of
docs/model.md (contact_model.py), relative error <= 1e-10."""

import numpy as np
import pytest

from analysis.lammps_files import write_sphere_data
from tests.support import hosts, pairs, runs

# each law switches a term on or off, so that every specialised kernel of both engines is checked
LAWS = {
    "paper": (1.0, 5.0, 5.0, 0.5),
    "stiff_rough": (1.3, 4.0, 6.0, 0.4),
    "no_rotation": (0.8, 2.0, 0.0, 0.5),
    "frictionless": (1.0, 5.0, 5.0, 0.0),
    "undamped": (1.0, 0.0, 5.0, 0.5),
    "conservative": (1.0, 0.0, 0.0, 0.0),
}


def assert_matches_model(got, configs, placed, law_of, arms):
    atoms, pair_positions = placed
    f_exp, t_exp, regimes = pairs.expected(configs, pair_positions, law_of, arms)
    f_got = np.column_stack([got["fx"], got["fy"]])
    scale = np.maximum(np.linalg.norm(f_exp, axis=1), 1e-300)
    rel_f = np.linalg.norm(f_got - f_exp, axis=1) / scale
    assert rel_f.max() <= 1e-10, f"worst force error {rel_f.max():.3e} at atom {rel_f.argmax() + 1}"
    d = np.array([a["d"] for a in atoms])
    nonzero = np.abs(t_exp) > 0
    rel_t = np.abs(got["tqz"] - t_exp) / (np.abs(t_exp) + 1e-16 * scale * d)
    assert (
        not nonzero.any() or rel_t[nonzero].max() <= 1e-10
    ), f"worst torque error {rel_t[nonzero].max():.3e}"
    assert np.all(got["tqz"][~nonzero] == 0.0)
    return regimes


def write_pairs(run_dir, configs, ntypes):
    placed = pairs.place(configs)
    run_dir.mkdir(parents=True)
    write_sphere_data(
        run_dir / "pairs.data", (0.0, pairs.BOX, 0.0, pairs.BOX), placed[0], ntypes=ntypes
    )
    return placed


@pytest.mark.parametrize("engine", runs.ENGINES)
@pytest.mark.parametrize("law", list(LAWS))
@pytest.mark.parametrize("arms", ["contact", "radius"])
def test_forces_and_torques_match_independent_model(tmp_path, engine, law, arms):
    configs = pairs.pair_configurations()
    placed = write_pairs(tmp_path / "state", configs, ntypes=2)
    coeffs = LAWS[law]
    got = runs.forces(
        engine,
        tmp_path / "run",
        tmp_path / "state" / "pairs.data",
        {(1, 1): coeffs, (1, 2): coeffs, (2, 2): coeffs},
        arms,
    )
    regimes = assert_matches_model(got, configs, placed, lambda types: coeffs, arms)
    if coeffs[2] > 0 and coeffs[3] > 0:  # the pairs reach both friction regimes
        assert regimes["viscous"] >= 4 and regimes["coulomb"] >= 4, regimes


# LAMMPS only (the kernel has one law for every pair, docs/model.md), with newton on and off (off:
# a pair across the periodic boundary is computed on both sides)
@pytest.mark.parametrize("engine", hosts.MODES)
@pytest.mark.parametrize("newton", ["on", "off"])
@pytest.mark.parametrize("arms", ["contact", "radius"])
def test_lammps_looks_up_the_law_of_each_type_pair(tmp_path, engine, newton, arms):
    configs = pairs.pair_configurations(type_pairs=pairs.TYPE_PAIRS, diameters=pairs.TYPE_DIAMETERS)
    placed = write_pairs(tmp_path / "state", configs, ntypes=3)
    got = runs.forces(
        engine, tmp_path / "run", tmp_path / "state" / "pairs.data", pairs.TYPE_LAWS, arms, newton
    )
    regimes = assert_matches_model(got, configs, placed, pairs.TYPE_LAWS.__getitem__, arms)
    assert regimes["viscous"] >= 4 and regimes["coulomb"] >= 4, regimes
