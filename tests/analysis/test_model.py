# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The scene rules of analysis/model.py against docs/model.md: the level a grain holds is
floor((y - y0)/dz) at the base minimum, clamped at 0; the base's phase counts from its minimum and
its height is A (1 - cos 2 pi phase); the base disks drawn from the geometry are those the deck
builds."""

import math

import numpy as np
import pytest

from analysis import model, parameters
from analysis.lammps_files import read_dump
from tests.support import scene


def test_levels_at_minimum_floor_and_clamp():
    y = np.array([-0.3, 0.0, 1.19, 1.2, 5.0])
    assert model.levels_at_minimum(y, 0.0, 1.2).tolist() == [0, 0, 0, 1, 4]
    assert model.levels_at_minimum([2.5], 0.5, 1.0).tolist() == [2]


def test_base_phase_and_height():
    assert model.base_phase(400, 200) == 0.0
    assert model.base_phase(450, 200) == 0.25
    assert model.base_height(0.0, 1.0) == 0.0
    assert model.base_height(0.5, 1.0) == pytest.approx(2.0)
    assert model.base_height(0.25, 0.7) == pytest.approx(0.7)


BASES = [
    dict(s=20),
    dict(s=9, mirror="yes"),
    dict(s=10, base="symmetric"),
    dict(s=10, base="flat"),
    dict(s=45, width=30, base="symmetric", mirror="yes"),
    dict(s=1, tooth_height=0.5, base_spacing=0.2),
]


@pytest.mark.parametrize(
    "variables", BASES, ids=lambda v: " ".join(f"{k}={x}" for k, x in v.items())
)
def test_base_disks_are_the_decks(tmp_path, variables):
    """The base the pictures draw from the geometry is the base the deck builds: the same disks at
    the same centres, in the same order (the deck's type-2 atoms before any step)."""
    scene.run_scene(
        tmp_path, scene.deck_text(scene.STATE_DUMP, stop=True), h=1, **variables
    ).check()
    state = read_dump(tmp_path / "state.dump")
    base = state["type"] == 2
    built = np.c_[state["x"][base], state["y"][base]]
    values = {**parameters.defaults(), **{k: str(v) for k, v in variables.items()}}
    drawn = model.base_disks(values)
    assert model.base_disk_count(values) == len(drawn) == len(built)
    assert np.abs(drawn - built).max() < 1e-9


def test_base_disk_count_of_a_base_too_large_to_build():
    # counted without overflow errors: a huge number or inf, never a wrap-around
    values = {**parameters.defaults(), "width": 1e308}
    assert model.base_disk_count(values) > 1e300
    assert model.base_disk_count({**values, "base": "flat"}) == math.inf
    assert model.base_disk_count({**parameters.defaults(), "base_spacing": 1e-300}) > 1e300
