# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Restart and data-file round trips: coefficients and settings survive write_restart /
read_restart and write_data / read_data, giving identical forces; fix flow/strata's state
continues from a restart file, and restart data of another layout is refused."""

import struct

import numpy as np
import pytest

from analysis.lammps_files import read_dump
from analysis.results import Summary
from tests.support import hosts
from tests.support.decks import FORCE_DUMP, HEADER_2D, LOAD_STYLES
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


# fix flow/strata's restart data: read back in the layout it was written in, or refused by name
FLOW = (
    "region box block 0 10 0 10 -0.5 0.5\ncreate_box 1 box\ncreate_atoms 1 single 5 5 0\n"
    "set type 1 diameter 1.0\npair_style gran/lj\npair_coeff * * 1.0 0.0 0.0 0.0\n"
    "velocity all set 0.5 0.0 0.0\n"
)
FLOW_FIXES = (
    "thermo_style custom step\nfix nve all nve\nfix two all enforce2d\n"
    "fix flow all flow/strata 10 0.0 1.0 2 equilibrate 0 cycles 4 blocks 2 "
    "summary summary.json meta f 0.5\n"
)
RESUME = (
    LOAD_STYLES + "read_restart ../a/state.restart\ncomm_modify vel yes\n" + FLOW_FIXES + "run 20\n"
)
FORMAT_MARK = -2.0  # the first double of the fix's restart data (format 2)


@pytest.fixture
def flow_restart(lammps, tmp_path, engine):
    lammps(
        HEADER_2D + FLOW + FLOW_FIXES + "run 20\nwrite_restart state.restart\n",
        name="a",
        engine=engine,
        variables={"newton": "on"},
    ).check()
    return tmp_path / "a" / "state.restart"


@pytest.mark.parametrize("engine", hosts.MODES)
def test_flow_strata_restart_continues_the_run(lammps, tmp_path, flow_restart, engine):
    first = Summary.load(tmp_path / "a")
    assert first.blocks_done == 1 and first.data["step"] == 20
    lammps(RESUME, name="b", engine=engine).check()
    resumed = Summary.load(tmp_path / "b")
    assert resumed.finished and resumed.blocks_done == 2
    assert resumed.block_values[0] == first.block_values[0]
    assert resumed.data["resumed_from_run"] == first.run_id
    assert (resumed.data["first_step"], resumed.data["step"], resumed.steps_done) == (20, 40, 20)


@pytest.mark.parametrize("engine", hosts.MODES)
@pytest.mark.parametrize(
    "mark, words", [(-3.0, "format 3, but this version"), (10.0, "older fix flow/strata")]
)
def test_flow_strata_restart_of_another_layout_is_refused(
    lammps, tmp_path, flow_restart, engine, mark, words
):
    """A file of another layout (a later format, or format 1 that began with N = 10) stops the
    continued run with an error that says so, before it writes anything."""
    data = flow_restart.read_bytes()
    written = struct.pack("<dd", FORMAT_MARK, 10.0)
    assert data.count(written) == 1
    flow_restart.write_bytes(data.replace(written, struct.pack("<dd", mark, 10.0)))
    res = lammps(RESUME, name="b", engine=engine)
    assert res.returncode != 0
    error = next(l for l in res.output.splitlines() if l.startswith("ERROR"))
    assert "fix flow/strata" in error and words in error and "start a new run" in error, error
    assert not (tmp_path / "b" / "summary.json").exists()
