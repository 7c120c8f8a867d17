# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Resuming the deck from its restart files: they are written at the block ends; a resumed run
continues the same physics and scene, or stops before any output with an error naming what
differs or what is missing; resumed from the final restart it writes the same summary."""

import pytest

from tests.support import scene
from tests.support.scene import TINY


@pytest.fixture(scope="module")
def first_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("first")
    scene.run_on("launcher", out, restarts="last", **TINY).check()
    return out


@pytest.mark.parametrize(
    "name, value",
    [
        ("s", 5),
        ("width", 21),
        ("tooth_height", 1.5),
        ("A", 0.8),
        ("f", 0.25),
        ("dt", 0.004),
        ("g", 4.0),
        ("gamma_n", 4.0),
        ("mu", 0.4),
        ("arms", "radius"),
        ("seed", 7),
        ("base", "symmetric"),
        ("mirror", "yes"),
        ("step_limit", 0.2),
        ("dmin", 0.8),
    ],
)
def test_resume_with_other_physics_stops_naming_it(first_run, tmp_path, name, value):
    restart = sorted(first_run.glob("restart.*"), key=lambda p: int(p.suffix[1:]))[0]
    res = scene.run_on(
        "launcher", tmp_path, **dict(TINY, resume="yes", restart_file=restart, **{name: value})
    )
    assert res.returncode != 0
    error = next(l for l in res.output.splitlines() if l.startswith("ERROR"))
    assert f" {name} = " in error and "restart" in error, error
    assert not (tmp_path / "summary.json").exists() and not list(tmp_path.glob("restart.*"))


def test_resume_from_the_final_restart_writes_the_same_summary(first_run, tmp_path):
    first = scene.summary(first_run / "summary.json")
    final_step = first["steps_per_cycle"] * TINY["cycles"]
    final = first_run / f"restart.{final_step}"
    scene.run_on("launcher", tmp_path, **dict(TINY, resume="yes", restart_file=final)).check()
    again = scene.summary(tmp_path / "summary.json")
    assert again["status"] == "finished" and again["finished"] is True
    assert again["overall"] == first["overall"] and again["levels"] == first["levels"]
    assert again["resumed_from_run"] == first["run_id"] != again["run_id"]
    # the cost of the continued run is its own: no step was left to do
    assert again["steps_done"] == 0 and again["first_step"] == again["step"] == final_step


def test_resume_without_restart_file_says_so(tmp_path):
    res = scene.run_on("launcher", tmp_path, **dict(TINY, resume="yes"))
    assert res.returncode != 0 and "restart_file = none" in res.output
    assert "resume yes continues" in res.output
    assert not (tmp_path / "summary.json").exists()


def test_default_restart_files_at_block_ends(tmp_path):
    """restart_every 0 (default): one restart file at the end of each block. With equilibrate
    1 and blocks of 2 cycles the blocks end at cycles 3, 5, 7 (steps 1200, 2000, 2800, the last
    one the end of the run), which is not every 2 cycles from step 0. (The default protocol,
    1000 cycles, equilibrate 100, blocks of 90, is such a case.)"""
    scene.run_scene(
        tmp_path, s=10, h=1, width=30, cycles=7, equilibrate=1, blocks=3, restarts="all"
    ).check()
    names = sorted(p.name for p in tmp_path.glob("restart.*"))
    assert names == ["restart.1200", "restart.2000", "restart.2800"], names
