# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The styles' hot loops have AVX-512, AVX2 and baseline versions, picked at load time for the
processor (SAWTOOTH_HOT in plugin/contact_batch.cpp). They must do the same IEEE operations: the
scene deck settling a fresh grid, where any difference grows, runs to the same state bit for bit
in lmp_sawtooth and in its twin built with the dispatch off (the baseline only). On a processor
without AVX2 both run the baseline and the test says nothing more."""

import numpy as np
import pytest

from analysis import engines
from analysis.engines import DECK_HEAD
from analysis.lammps_files import read_dump

DECK = (
    DECK_HEAD + "include ${inputs}/scene.lmp\ninclude ${inputs}/dynamics.lmp\nrun 12000\n"
    "write_dump all custom state.dump id x y vx vy omegaz fx fy tqz "
    "modify sort id format float %.17g\n"
)
VARS = dict(s=10, h=4, width=30, cycles=1, equilibrate=0, blocks=1, out=".")


def test_dispatched_versions_run_the_baseline_trajectory(tmp_path):
    """30 cycles from the grid (impacts on the base, settling, rolling): every grain's position,
    velocity, spin, force and torque equal the baseline build's bit for bit."""
    twin = engines.paths().get("launcher_undispatched")
    if not twin:
        pytest.skip("an installed tree has no undispatched twin of the launcher")
    for name, engine in (
        ("dispatched", engines.get("launcher")),
        ("baseline", engines.Launcher(twin)),
    ):
        engine.run_deck(DECK, tmp_path / name, variables=VARS).check()
    a = read_dump(tmp_path / "dispatched" / "state.dump")
    b = read_dump(tmp_path / "baseline" / "state.dump")
    assert np.abs(a["omegaz"]).max() > 0.1 and np.abs(a["fy"]).max() > 1.0  # a live state
    for k in ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz"):
        assert np.array_equal(a[k], b[k]), k
