# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The scene deck's field variables: `-var field yes` defines fix flow/field with the deck's
bins, the same grid as the kernel's `--field yes` with options of the same names; summed over
x and phase with the levels as height bins and every step sampled, the field is the run's own
level flow (fix flow/strata beside it); a field value that cannot work is refused before
anything is built, with the variable named; `field_forces yes` measures the levels' balance on
both engines, in the same layout; `field no` (the default) writes no field and leaves none of an
earlier run."""

import json

import numpy as np
import pytest

from lammps.formats import AvgChunkFile

from analysis import flow_field, parameters
from tests.support import scene

POINT = dict(s=10, h=2, width=20, cycles=12, equilibrate=2, blocks=5)
FIELD = dict(field="yes", field_nx=5, field_nphase=4, field_every=1)


def grid(out):
    return json.loads((out / "field.json").read_text())["grid"]


@pytest.mark.parametrize("height", ["cycle", "moving"])
def test_the_deck_and_the_kernel_bin_the_same_grid(tmp_path, height):
    params = dict(POINT, **FIELD, field_height=height)
    scene.run_on("launcher", tmp_path / "lammps", **params).check()
    scene.run_on("reference", tmp_path / "kernel", **params).check()
    lammps, kernel = grid(tmp_path / "lammps"), grid(tmp_path / "kernel")
    assert lammps == kernel
    assert (lammps["nx"], lammps["nphase"], lammps["height"]) == (5, 4, height)
    assert lammps["tooth_width"] == pytest.approx(POINT["width"] / POINT["s"])
    expected_amplitude = scene.DEFAULTS["A"] if height == "moving" else 0
    assert lammps["amplitude"] == pytest.approx(expected_amplitude)


def test_the_field_summed_over_x_and_phase_is_the_level_flow(tmp_path):
    """With the levels as height bins and every step sampled: per block and level, the field
    summed over x and phase has fix flow/strata's grain number and mean vx (strata.dat)."""
    levels = int(np.ceil((scene.DEFAULTS["tooth_height"] + 3 * POINT["h"] + 10) / 1.2))
    out = tmp_path / "run"
    scene.run_on("launcher", out, **POINT, **FIELD, field_nz=levels).check()
    field = flow_field.Field.load(out / "field.json")
    v, n = flow_field.level_flows(field), flow_field.level_counts(field)
    compared = 0
    for l, chunk in enumerate(AvgChunkFile(str(out / "strata.dat")).chunks):
        assert np.allclose(n[:, l], chunk["ncount"], rtol=1e-9, atol=1e-12), l
        occupied = np.asarray(chunk["ncount"]) > 0
        assert np.allclose(v[occupied, l], np.asarray(chunk["vx"])[occupied], rtol=1e-9, atol=1e-12)
        compared += occupied.sum()
    assert compared >= 10


@pytest.mark.parametrize(
    "variables, named",
    [
        (dict(field_every=7), "field_samples = "),
        (dict(field_blocks=3), "field_block_cycles = "),
        (dict(field_nphase=500), "field_nphase = 500"),
        (dict(field_nx=0), "field_nx = 0"),
        (dict(field_height="up"), "field_height = up"),
        (dict(field="maybe"), "field = maybe"),
        (dict(field_forces="maybe"), "field_forces = maybe"),
        (dict(field_forces="yes", field="no"), "field_forces = yes"),
        (dict(field_forces="yes", field_height="moving"), "field_forces = yes"),
        (dict(field_forces="yes", equilibrate=0, blocks=4), "field_forces = yes"),
    ],
)
def test_a_field_that_cannot_work_is_refused_before_building(tmp_path, variables, named):
    run = scene.run_on("launcher", tmp_path / "run", **{**POINT, **FIELD, **variables})
    assert run.returncode != 0
    assert f"Deck variable: {named}" in run.output
    assert not (tmp_path / "run" / "summary.json").exists()


def test_the_deck_and_the_kernel_measure_the_same_balance(tmp_path):
    """field_forces yes: fix flow/field's forces keyword on the deck's fix base/contact, the
    kernel's --field_forces yes; both write field.forces.npy of the same shape, axes and
    quantities, each closing Newton's third law (the base's impulse summed over the levels is
    the grains' total)."""
    params = dict(POINT, **FIELD, field_forces="yes")
    scene.run_on("launcher", tmp_path / "lammps", **params).check()
    scene.run_on("reference", tmp_path / "kernel", **params).check()
    lammps, kernel = (flow_field.Field.load(tmp_path / e) for e in ("lammps", "kernel"))
    assert lammps.meta["forces"]["fix"] == "base_contact" and kernel.meta["forces"]["fix"] is None
    for key in ("shape", "axes", "quantities", "file"):
        assert lammps.meta["forces"][key] == kernel.meta["forces"][key], key
    for f in (lammps, kernel):
        impulse, base = f.forces[:, 0], f.forces[:, 1]
        assert np.allclose(base.sum(axis=-1), impulse.sum(axis=-1), atol=1e-10 * abs(impulse).max())


def test_no_field_by_default_and_none_left_of_an_earlier_run(tmp_path):
    assert parameters.defaults()["field"] == "no"
    out = tmp_path / "run"
    scene.run_on("launcher", out, **POINT, **FIELD).check()
    assert (out / "field.npy").exists()
    scene.run_on("launcher", out, **POINT).check()
    assert not (out / "field.json").exists() and not (out / "field.npy").exists()
