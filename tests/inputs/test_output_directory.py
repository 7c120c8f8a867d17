# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The output directory of a scene run: nested missing directories are made on every engine;
LAMMPS refuses a path with spaces before anything is made, the kernel takes it."""

import pytest

from analysis import engines
from tests.support import scene
from tests.support.scene import ENGINES, LAMMPS_ENGINES, TINY


@pytest.mark.parametrize("engine", ENGINES)
def test_nested_missing_output_directory_is_created(engine, tmp_path):
    out = tmp_path / "a" / "b" / "c"
    params = dict(TINY, cycles=2, equilibrate=0, blocks=1)
    if engine == "reference":
        res = engines.get("reference").run_scene(params, out)
    else:
        scene.needs(engine)
        v = {"inputs": str(scene.INPUTS), "out": str(out), **params}
        res = engines.run_lammps(scene.DECK, tmp_path, variables=v, engine=engine)
    res.check()
    assert scene.summary(out / "summary.json")["finished"] is True


@pytest.mark.parametrize("engine", LAMMPS_ENGINES)
def test_output_path_with_spaces_is_refused_before_anything_is_made(engine, tmp_path):
    scene.needs(engine)
    v = {"inputs": str(scene.INPUTS), "out": "runs/x y/z", **TINY}
    res = engines.run_lammps(scene.DECK, tmp_path, variables=v, engine=engine)
    assert res.returncode != 0
    assert "out = 'runs/x y/z' is not allowed; it must be a path without spaces" in res.output
    assert not (tmp_path / "runs").exists()


def test_kernel_takes_output_paths_with_spaces(tmp_path):
    out = tmp_path / "x y" / "z"
    scene.run_on("reference", out, **dict(TINY, cycles=2, equilibrate=0, blocks=1)).check()
    assert scene.summary(out / "summary.json")["finished"] is True
