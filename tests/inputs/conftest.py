# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Shared runs of the scene tests. `short_run` runs inputs/in.sawtooth once on a small scene
(L = 30, s = 10, h = 2: 60 grains, 6 cycles of 400 steps) with two full-precision dumps spliced
in before its run: every grain at every step, and the base every 25 steps; the deck's own
trajectory dump is switched on too (-var dump_every 100)."""

import functools

import pytest

from analysis import lammps_files, parameters
from tests.inputs import scene
from tests.inputs.scene import DUMPS, SHORT


class ShortRun:
    def __init__(self, cwd, result):
        self.cwd, self.result = cwd, result
        self.variables = dict(SHORT)
        self.N = parameters.steps_per_cycle(scene.DEFAULTS["f"], scene.DEFAULTS["dt"])

    @functools.cached_property
    def summary(self):
        return scene.summary(self.cwd)

    @functools.cached_property
    def grains(self):
        return lammps_files.read_dump_frames(self.cwd / "grains.dump")

    @functools.cached_property
    def base(self):
        return lammps_files.read_dump_frames(self.cwd / "base.dump")


@pytest.fixture(scope="session")
def short_run(tmp_path_factory):
    cwd = tmp_path_factory.mktemp("short_run")
    res = scene.run_scene(cwd, scene.deck_text(before_run=DUMPS), **SHORT).check()
    return ShortRun(cwd, res)
