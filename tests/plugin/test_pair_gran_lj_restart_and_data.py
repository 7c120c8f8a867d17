# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""gran/lj's restart and data-file round trips: coefficients and settings survive write_restart /
read_restart and write_data / read_data, giving identical forces, on every host. (fix
flow/strata's restart data: test_fix_flow_strata.py.)"""

import numpy as np
import pytest

from analysis.lammps_files import read_dump
from tests.support import hosts
from tests.support.decks import FORCE_DUMP, HEADER_2D
from tests.support.packing import SETUP, dense_packing

HEADER = HEADER_2D.replace("boundary p p p", "boundary p f p")
MIXED = SETUP.replace(
    "pair_style gran/lj\npair_coeff * * 1 5 5 0.5\n",
    "pair_style gran/lj arms radius overlap_limit 0.5\n"
    "pair_coeff 1 1 1.2 4 3 0.4\npair_coeff 1 2 0.9 6 2 0.6 0.9\n"
    "pair_coeff 2 2 1 5 5 0.5\n",
)
FIXES = SETUP[SETUP.index("fix nve") :]


def first_run(lammps, tmp_path, engine):
    (tmp_path / "a").mkdir()
    dense_packing(tmp_path / "a" / "packing.data")
    lammps(
        HEADER + MIXED + "run 30\nwrite_restart state.restart\nwrite_data state.data pair ij\n"
        "run 0\n" + FORCE_DUMP,
        name="a",
        engine=engine,
        variables={"newton": "on"},
    ).check()
    return read_dump(tmp_path / "a" / "forces.dump")


@pytest.mark.parametrize("engine", hosts.MODES)
def test_restart_round_trip_gives_identical_forces(lammps, tmp_path, engine):
    before = first_run(lammps, tmp_path, engine)
    res = lammps(
        HEADER + "read_restart ../a/state.restart\ncomm_modify vel yes\n"
        "neigh_modify delay 0 every 1 check yes exclude type 2 2\n"
        + FIXES
        + "run 0\n"
        + FORCE_DUMP,
        name="b",
        engine=engine,
        variables={"newton": "on"},
    ).check()
    assert "radius arms" in res.stdout
    after = read_dump(tmp_path / "b" / "forces.dump")
    for k in ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz"):
        assert np.array_equal(before[k], after[k]), k


@pytest.mark.parametrize("engine", hosts.MODES)
def test_data_file_round_trip_gives_identical_forces(lammps, tmp_path, engine):
    before = first_run(lammps, tmp_path, engine)
    text = (tmp_path / "a" / "state.data").read_text()
    assert "PairIJ Coeffs # gran/lj" in text
    lammps(
        HEADER + "pair_style gran/lj arms radius overlap_limit 0.5\n"
        "read_data ../a/state.data\nneigh_modify delay 0 every 1 check yes exclude type 2 2\n"
        "group grains type 1\n" + FIXES + "run 0\n" + FORCE_DUMP,
        name="b",
        engine=engine,
        variables={"newton": "on"},
    ).check()
    after = read_dump(tmp_path / "b" / "forces.dump")
    for k in ("fx", "fy", "tqz"):
        assert np.allclose(before[k], after[k], rtol=0, atol=1e-12 * np.abs(before[k]).max()), k
