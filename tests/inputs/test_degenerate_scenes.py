# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Degenerate scenes on every engine: a base too narrow for its disks, or with gaps a grain
falls through, is refused before any output; teeth narrower than a grain are warned about, and
the run goes on."""

import pytest

from tests.support import scene
from tests.support.scene import ENGINES, TINY


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize(
    "params, words",
    [
        (dict(width=1, s=20), "narrower than a base disk"),
        (dict(width=20, s=10, base_spacing=1.3), "fall between"),
        (dict(width=20, base="flat", base_spacing=1.5), "fall between"),
    ],
)
def test_degenerate_base_is_refused(engine, tmp_path, params, words):
    res = scene.run_on(engine, tmp_path, **dict(TINY, **params))
    assert res.returncode != 0 and words in res.output, res.output[-1000:]
    assert not (tmp_path / "summary.json").exists()


@pytest.mark.parametrize("engine", ENGINES)
def test_teeth_narrower_than_a_grain_are_warned_about(engine, tmp_path):
    scene_of_narrow_teeth = dict(
        TINY, width=20, s=40, base_d=0.2, cycles=2, equilibrate=0, blocks=1
    )
    res = scene.run_on(engine, tmp_path, **scene_of_narrow_teeth).check()
    assert "cannot enter the valleys" in res.output
    # a warning, not a stop: the run is measured to its end
    s = scene.summary(tmp_path / "summary.json")
    assert s["finished"] is True and s["blocks_done"] == 1
