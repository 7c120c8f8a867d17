# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The pair count gran/lj gives compute pair (the deck's v_pairs column): on the scene's first
state, its own list holds as many pairs as LAMMPS's list of the same cutoffs, as LAMMPS itself
counts them ('Total # of neighbors', which says 0 while the style lists its pairs itself)."""

import re

import pytest

from tests.support import hosts, scene

PRINT = 'print "PAIRS ${pairs}"\n'


def pairs_and_lammps_count(tmp_path, name, engine, neigh):
    """The pair count after 'run 0' on the scene deck's state, and LAMMPS's neighbour total."""
    switch = (
        "pair_style gran/lj arms ${arms} overlap_limit ${overlap_limit} step_limit ${step_limit} "
        f"neigh {neigh}\n"
    )
    deck = scene.deck_text(switch + "run 0\n" + PRINT, stop=True)
    res = scene.run_scene(tmp_path / name, deck, engine=engine, s=10, h=4, width=30).check()
    pairs = int(re.search(r"^PAIRS (\d+)$", res.stdout, re.M).group(1))
    total = int(re.search(r"^Total # of neighbors = (\d+)$", res.stdout, re.M).group(1))
    return pairs, total


@pytest.mark.parametrize("engine", hosts.MODES)
def test_own_list_count_is_lammps_count(tmp_path, engine):
    own_pairs, own_total = pairs_and_lammps_count(tmp_path, "own", engine, "own")
    lammps_pairs, lammps_total = pairs_and_lammps_count(tmp_path, "lammps", engine, "lammps")
    assert own_total == 0, "LAMMPS counted a list the style does not use"
    assert lammps_total > 100  # 120 grains in contact rows: a real count
    assert own_pairs == lammps_pairs == lammps_total
