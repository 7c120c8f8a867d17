# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The golden runs (tests/golden/) on every engine: a four-cycle scene, rerun and compared number
by number with the committed summaries, within a round-off-scaled tolerance; other round-off
stays within it, and a change of one coefficient by a part in a million does not."""

import json

import pytest

from analysis import parameters
from tests.support import golden_run, runs

GOLDEN = json.loads(golden_run.GOLDEN.read_text())
KERNEL_GOLDEN = json.loads(golden_run.KERNEL_GOLDEN.read_text())

# (engine, own_grid, golden): the deck's scene on LAMMPS and on the kernel, and the kernel's grid
RUNS = {
    "launcher": ("launcher", False, GOLDEN),
    "reference": ("reference", False, GOLDEN),
    "reference_own_grid": ("reference", True, KERNEL_GOLDEN),
}


def rerun(tmp_path, name, **change):
    engine, own_grid, golden = RUNS[name]
    summary = golden_run.run(engine, tmp_path, golden_run.SCENE | change, own_grid=own_grid)
    return golden_run.numbers(summary), golden["numbers"]


def test_golden_files_are_the_scene_they_say():
    for golden in (GOLDEN, KERNEL_GOLDEN):
        assert golden["scene"] == golden_run.SCENE
        assert golden["numbers"]["finished"] and golden["numbers"]["levels_used"] >= 5
    assert golden_run.differences(
        KERNEL_GOLDEN["numbers"], GOLDEN["numbers"]
    ), "the kernel's own grid should be another initial state"


@pytest.mark.parametrize("engine", runs.ENGINES)
def test_engine_reproduces_the_golden_run(tmp_path, engine):
    got = golden_run.numbers(golden_run.run(engine, tmp_path))
    diff = golden_run.differences(got, GOLDEN["numbers"])
    assert not diff, f"{len(diff)} numbers differ from tests/golden/scene.json, first: {diff[:5]}"


def test_kernel_reproduces_the_golden_run_of_its_own_grid(tmp_path):
    got, golden = rerun(tmp_path, "reference_own_grid")
    diff = golden_run.differences(got, golden)
    assert not diff, f"{len(diff)} numbers differ from tests/golden/kernel_scene.json: {diff[:5]}"


@pytest.mark.parametrize("name", list(RUNS))
@pytest.mark.parametrize("skin", [0.3, 0.45])
def test_round_off_of_another_summation_order_stays_within_tolerance(tmp_path, name, skin):
    """Another skin orders the neighbour lists, hence the force sums, differently: the same
    physics with other round-off, which the chaos of four cycles amplifies."""
    got, golden = rerun(tmp_path, name, skin=skin)
    assert not golden_run.differences(got, golden)
    assert golden_run.differences(
        got, golden, tolerance=0.0
    ), "no round-off difference at all: this does not test the tolerance"


@pytest.mark.parametrize("name", list(RUNS))
@pytest.mark.parametrize("coefficient", ["gamma_n", "mu"])
def test_a_perturbed_coefficient_fails_the_comparison(tmp_path, name, coefficient):
    # the golden scene leaves both at the deck's defaults
    assert coefficient not in golden_run.SCENE
    value = parameters.defaults()[coefficient]
    got, golden = rerun(tmp_path, name, **{coefficient: value * (1 + 1e-6)})
    diff = golden_run.differences(got, golden)
    worst = max(abs(a - b) for _, a, b in diff if golden_run.is_number(b))
    print(f"{name}, {coefficient} x (1 + 1e-6): {len(diff)} numbers differ, worst by {worst:.2e}")
    assert len(diff) >= 10 and worst > 100 * golden_run.TOLERANCE
