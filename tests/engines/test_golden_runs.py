# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The golden run (tests/golden/) on every engine: a four-cycle scene, rerun and compared number
by number with the committed summary, within a round-off-scaled tolerance; and the comparison
fails when one coefficient changes by a part in a million."""

import json

import pytest

from tests.engines import golden_run, runs

GOLDEN = json.loads(golden_run.GOLDEN.read_text())


def test_golden_file_is_the_scene_it_says():
    assert GOLDEN["scene"] == golden_run.SCENE
    assert GOLDEN["numbers"]["finished"] and GOLDEN["numbers"]["levels_used"] >= 5


@pytest.mark.parametrize("engine", runs.ENGINES)
def test_engine_reproduces_the_golden_run(tmp_path, engine):
    got = golden_run.numbers(golden_run.run(engine, tmp_path))
    diff = golden_run.differences(got, GOLDEN["numbers"])
    assert not diff, f"{len(diff)} numbers differ from tests/golden/scene.json, first: {diff[:5]}"


@pytest.mark.parametrize("engine", ["launcher", "reference"])
@pytest.mark.parametrize("skin", [0.3, 0.45])
def test_round_off_of_another_summation_order_stays_within_tolerance(tmp_path, engine, skin):
    """Another skin orders the neighbour lists, hence the force sums, differently: the same
    physics with other round-off, which the chaos of four cycles amplifies."""
    got = golden_run.numbers(golden_run.run(engine, tmp_path, golden_run.SCENE | {"skin": skin}))
    assert not golden_run.differences(got, GOLDEN["numbers"])
    assert golden_run.differences(got, GOLDEN["numbers"], tolerance=0.0), \
        "no round-off difference at all: this does not test the tolerance"


@pytest.mark.parametrize("engine", ["launcher", "reference"])
@pytest.mark.parametrize("name", ["gamma_n", "mu"])
def test_a_perturbed_coefficient_fails_the_comparison(tmp_path, engine, name):
    defaults = {"gamma_n": 5.0, "mu": 0.5}
    scene = golden_run.SCENE | {name: defaults[name] * (1 + 1e-6)}
    got = golden_run.numbers(golden_run.run(engine, tmp_path, scene))
    diff = golden_run.differences(got, GOLDEN["numbers"])
    worst = max(abs(a - b) for _, a, b in diff if golden_run.is_number(b))
    print(f"{engine}, {name} x (1 + 1e-6): {len(diff)} numbers differ, worst by {worst:.2e}")
    assert len(diff) >= 10 and worst > 100 * golden_run.TOLERANCE
