# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""gran/lj's own list tests its candidates eight at a time with AVX-512 where the processor has
it, and a scalar loop elsewhere; its select keeps only the listed pairs' indices and the gather
computes their distances again. Neither may change a trajectory: the contacts must be the same, in
the same order, with the same IEEE operations. Every run here ends in a full-precision dump that
must equal another build's byte for byte: the launcher's twin built without the dispatch (the
scalar list), and, where SAWTOOTH_BASELINE_LAUNCHER names one, another build of the launcher
(e.g. main's, to show a change of the pair style keeps the trajectory). The runs: a dense,
moving packing with many rebuilds, periodic images and ghosts, on 1 and 2 ranks with newton on
(the own list) and off (LAMMPS's list), and the scene deck settling a fresh grid on 1 and 2
ranks."""

import os

import numpy as np
import pytest

from analysis import engines
from analysis.engines import DECK_HEAD
from analysis.lammps_files import read_dump
from tests.support.decks import FORCE_DUMP, HEADER_2D
from tests.support.packing import SETUP, dense_packing

PACKING = (
    HEADER_2D.replace("boundary p p p", "boundary p f p")
    + "processors ${ranks} 1 1\n"
    + SETUP
    + "run 300\n"
    + FORCE_DUMP
)
SCENE = (
    DECK_HEAD + "include ${inputs}/scene.lmp\ninclude ${inputs}/dynamics.lmp\nrun 8000\n"
    "write_dump all custom forces.dump id x y vx vy omegaz fx fy tqz "
    "modify sort id format float %.17g\n"
)
SCENE_VARS = dict(s=10, h=6, width=30, cycles=1, equilibrate=0, blocks=1, out=".")
CASES = {
    "packing, 1 rank, newton on": (PACKING, 1, "on"),
    "packing, 2 ranks, newton on": (PACKING, 2, "on"),
    "packing, 1 rank, newton off": (PACKING, 1, "off"),
    "packing, 2 ranks, newton off": (PACKING, 2, "off"),
    "scene, 1 rank": (SCENE, 1, None),
    "scene, 2 ranks": (SCENE, 2, None),
}


def others():
    """The builds to compare with: (name, engine), or (name, reason it is missing)."""
    twin = engines.paths().get("launcher_undispatched")
    baseline = os.environ.get("SAWTOOTH_BASELINE_LAUNCHER")
    return [
        (
            "undispatched twin",
            engines.Launcher(twin) if twin else "an installed tree has no undispatched twin",
        ),
        (
            "baseline",
            engines.Launcher(baseline) if baseline else "SAWTOOTH_BASELINE_LAUNCHER is not set",
        ),
    ]


def dump(engine, case, cwd):
    deck, ranks, newton = CASES[case]
    cwd.mkdir(parents=True)
    if deck is PACKING:
        dense_packing(cwd / "packing.data")
        variables = {"newton": newton, "ranks": ranks}
    else:
        variables = SCENE_VARS
    engine.run_deck(deck, cwd, variables=variables, ranks=ranks).check()
    return (cwd / "forces.dump").read_bytes()


@pytest.mark.parametrize("other", [0, 1], ids=["undispatched twin", "baseline"])
@pytest.mark.parametrize("case", list(CASES))
def test_the_same_trajectory_bit_for_bit(tmp_path, case, other):
    name, engine = others()[other]
    if isinstance(engine, str):
        pytest.skip(engine)
    mine = dump(engines.get("launcher"), case, tmp_path / "launcher")
    state = read_dump(tmp_path / "launcher" / "forces.dump")
    assert np.abs(state["omegaz"]).max() > 0.1 and np.abs(state["fy"]).max() > 1.0  # a live state
    assert mine == dump(engine, case, tmp_path / "other"), name
