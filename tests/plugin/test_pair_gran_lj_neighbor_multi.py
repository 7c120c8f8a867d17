# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""gran/lj on LAMMPS's lists ('neigh lammps') under 'neighbor multi': per-type collections and size
intervals (which call the pair style's atom2cut/radii2cut) find the same contacts as 'neighbor
bin', over a run with rebuilds;
an interval below an atom's contact range 2^(1/6) d is refused by LAMMPS. A type pair given
cutoff 0 (the scene deck's base) does not interact: with no exclusion, under 'bin' and 'multi',
the run is that of 'neigh_modify exclude type 2 2'; a 'multi' deck that leaves such a type
without bins is warned about, and its run is still that of 'bin'."""

import numpy as np
import pytest

from analysis.lammps_files import read_dump
from tests.support.decks import FORCE_DUMP, HEADER_2D
from tests.support.packing import dense_packing, setup

# LAMMPS's lists: the style's own list (test_pair_gran_lj_list.py) does not read the neighbor style
ON_LAMMPS_LISTS = setup("lammps")

HEADER = HEADER_2D.replace("boundary p p p", "boundary p f p")
INTERVALS = "neighbor 0.3 multi\nneigh_modify collection/interval 2 {base} {grains}\n"
# the base's own pair with cutoff 0 instead of the exclusion of SETUP
NO_BASE_PAIR = "pair_coeff 2 2 1 5 5 0.5 0\nneigh_modify exclude none\n"
UNBINNED = "gran/lj: neighbor multi with 1 atom type(s) of cutoff 0 to their own type"
NEIGHBOR = {
    "bin": "",
    "bin, base cutoff 0": NO_BASE_PAIR,
    "multi, base cutoff 0": NO_BASE_PAIR + "neighbor 0.3 multi\nneigh_modify binsize 0.5\n",
    "multi by type": "neighbor 0.3 multi\n",
    # base disks (d = 0.33: contact range 0.370) and grains (d <= 1: 1.1225)
    "multi by size": INTERVALS.format(base=0.38, grains=1.13),
}


def run(lammps, tmp_path, name, neighbor):
    (tmp_path / name).mkdir()
    dense_packing(tmp_path / name / "packing.data")
    return lammps(
        HEADER + ON_LAMMPS_LISTS + neighbor + "run 200\n" + FORCE_DUMP,
        name=name,
        variables={"newton": "on"},
    )


@pytest.mark.parametrize(
    "name", ["multi by type", "multi by size", "bin, base cutoff 0", "multi, base cutoff 0"]
)
def test_same_forces_as_bin(lammps, tmp_path, name):
    """200 steps of a dense, moving packing (several list rebuilds; the base disks overlap each
    other by half a diameter, so a base-base pair that interacted would change every base force):
    state and forces agree with 'neighbor bin' and the exclusion to round-off (only the order of
    the sums differs)."""
    run(lammps, tmp_path, "bin", NEIGHBOR["bin"]).check()
    res = run(lammps, tmp_path, "multi", NEIGHBOR[name]).check()
    assert ("pair build: half/multi" in res.stdout) == ("multi" in name)
    assert UNBINNED not in res.output
    same_state(tmp_path / "bin", tmp_path / "multi")


def same_state(a, b):
    """The states and forces of two runs agree to round-off (only the order of the sums
    differs)."""
    a, b = read_dump(a / "forces.dump"), read_dump(b / "forces.dump")
    for k in ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz"):
        scale = max(np.abs(a[k]).max(), 1.0)
        assert np.abs(a[k] - b[k]).max() <= 1e-10 * scale, k


def test_interval_below_the_contact_range_is_refused(lammps, tmp_path):
    """An interval up to 1.05 would hold every grain by diameter (d <= 1) but not by contact
    range (2^(1/6) d up to 1.12): LAMMPS must stop, so atom2cut reports the contact range."""
    res = run(lammps, tmp_path, "short", INTERVALS.format(base=0.38, grains=1.05))
    assert res.returncode != 0
    assert "Atom cutoff exceeds interval cutoffs for multi" in res.output


@pytest.mark.parametrize("binsize", ["", "neigh_modify binsize 0.5\n"])
def test_unbinned_type_under_multi_is_warned_about(lammps, tmp_path, binsize):
    """Under 'neighbor multi' a type of cutoff 0 to itself gets one bin the size of the box from
    LAMMPS unless neigh_modify binsize is given: the style says so (a warning: the forces are
    right, the builds slow)."""
    deck = NO_BASE_PAIR + "neighbor 0.3 multi\n" + binsize
    res = run(lammps, tmp_path, "warned", deck).check()
    assert (UNBINNED in res.output) == (binsize == "")
    run(lammps, tmp_path, "bin", NEIGHBOR["bin"]).check()
    same_state(tmp_path / "bin", tmp_path / "warned")
