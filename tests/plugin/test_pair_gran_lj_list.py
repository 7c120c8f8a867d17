# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""gran/lj's own neighbour list ('neigh auto' or 'own', plugin/pair_list.cpp) against LAMMPS's
('neigh lammps'), the independent path: over 200 steps of a dense, moving packing with many
rebuilds, periodic images and, on 2 ranks, ghosts of the other rank, state and forces agree to
round-off, with the base left out by a type exclusion, by cutoff 0, or by an include group whose
ghosts are mixed with the base's. (test_pair_gran_lj_batches.py checks both lists against the
independent pair-by-pair model.) Where the own list could not give LAMMPS's pairs, 'auto' takes
LAMMPS's (the same forces bit for bit) and says why, and 'own' stops naming the reason. Grains
growing within the neighbour cutoff keep their contacts; an atom growing past it, or atoms deleted
without LAMMPS reneighbouring, stop the run instead of losing contacts."""

import numpy as np
import pytest

from analysis.lammps_files import read_dump, read_sphere_data
from tests.support import hosts
from tests.support.decks import FORCE_DUMP, HEADER_2D, LAMMPS_LIST, OWN_LIST
from tests.support.packing import dense_packing, setup

HEADER = HEADER_2D.replace("boundary p p p", "boundary p f p")
# ways to leave the base's own pairs out; the include group also leaves out the grain-base pairs
# (in both lists alike), and its ghosts include the base's (no comm_modify group)
BASE = {
    "exclude type": "",
    "cutoff 0": "pair_coeff 2 2 1 5 5 0.5 0\nneigh_modify exclude none\n",
    # (the grains then fall through the base onto a reflecting floor)
    "include group": (
        "atom_modify first grains\nneigh_modify include grains\n"
        "fix floor grains wall/reflect ylo EDGE\n"
    ),
    # one grain 2900 above the layer: the own list's cells are coarsened to about two per atom
    "far grain": "change_box all y final 0 3000\nset atom 400 y 2900\n",
}
LAYOUTS = {1: "1 1 1", 2: "2 1 1", 3: "1 2 1"}


def with_list(lists, extra=""):
    return setup(lists) + extra


def run(
    lammps, tmp_path, name, body, np_=1, grid="1 1 1", newton="on", engine="launcher", header=HEADER
):
    (tmp_path / name).mkdir()
    dense_packing(tmp_path / name / "packing.data")
    deck = header + f"processors {grid}\n" + body
    return lammps(deck, name=name, variables={"newton": newton}, ranks=np_, engine=engine)


def same_state(tmp_path, a, b, grains_only=False):
    """Both runs' states agree to round-off (all atoms, or the grains: LAMMPS leaves the forces
    on atoms outside an include group as they were, and those slots change owners)."""
    one = read_dump(tmp_path / a / "forces.dump")
    two = read_dump(tmp_path / b / "forces.dump")
    assert np.array_equal(one["id"], two["id"])
    if grains_only:
        atoms = read_sphere_data(tmp_path / a / "packing.data")
        grains = np.isin(one["id"], atoms["id"][atoms["type"] == 1])
        one = {k: v[grains] for k, v in one.items()}
        two = {k: v[grains] for k, v in two.items()}
    for k in ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz"):
        scale = max(np.abs(one[k]).max(), 1.0)
        assert np.abs(one[k] - two[k]).max() <= 1e-10 * scale, k


@pytest.mark.parametrize("base", list(BASE))
@pytest.mark.parametrize("ranks", [1, 2, 3], ids=["1 rank", "2 ranks along x", "2 ranks along y"])
def test_same_run_as_lammps_lists(lammps, tmp_path, base, ranks):
    """200 steps (many rebuilds) from the own list and from LAMMPS's agree to round-off: every
    pair is found once, across the periodic seam and the ranks' boundary too."""
    np_, grid = min(ranks, 2), LAYOUTS[ranks]
    steps = "run 200\n" + FORCE_DUMP
    res = run(lammps, tmp_path, "lammps", with_list("lammps", BASE[base]) + steps, np_, grid)
    assert LAMMPS_LIST in res.check().stdout
    res = run(lammps, tmp_path, "own", with_list("auto", BASE[base]) + steps, np_, grid)
    assert OWN_LIST in res.check().stdout
    assert "Neighbor list builds = " in res.stdout
    builds = int(res.stdout.split("Neighbor list builds = ")[-1].split()[0])
    assert builds >= 10, builds
    same_state(tmp_path, "lammps", "own", grains_only=base == "include group")


@pytest.mark.parametrize("engine", hosts.MODES)
def test_same_step_forces_on_every_host(lammps, tmp_path, engine):
    """The forces of the packing as read, from either list, in each way of running LAMMPS."""
    steps = "run 0\n" + FORCE_DUMP
    run(lammps, tmp_path, "lammps", with_list("lammps") + steps, engine=engine).check()
    assert (
        OWN_LIST
        in run(lammps, tmp_path, "own", with_list("own") + steps, engine=engine).check().stdout
    )
    same_state(tmp_path, "lammps", "own")


OBSTACLES = {
    "newton off": ("", "off", "newton off for pairs"),
    "hybrid": ("", "on", "pair_style hybrid"),
    "group exclusion": ("neigh_modify exclude group base base\n", "on", "exclude group"),
    "comm mode multi": (
        "neighbor 0.3 multi\ncomm_modify mode multi\n",
        "on",
        "comm_modify mode multi",
    ),
    "respa": ("run_style respa 2 2\n", "on", "run_style respa"),
}


@pytest.mark.parametrize("case", list(OBSTACLES))
def test_lammps_lists_where_the_own_list_cannot_do(lammps, tmp_path, case):
    """'auto' falls back to LAMMPS's list and says why (its forces are those of 'neigh lammps'
    bit for bit); 'own' refuses, naming the reason."""
    extra, newton, reason = OBSTACLES[case]
    for lists in ("lammps", "auto", "own"):
        body = with_list(lists, extra)
        if case == "hybrid":
            body = body.replace(
                f"pair_style gran/lj neigh {lists}\npair_coeff * *",
                f"pair_style hybrid/overlay gran/lj neigh {lists} zero 1.0\n"
                "pair_coeff * * zero\npair_coeff * * gran/lj",
            )
        res = run(lammps, tmp_path, lists, body + "run 0\n" + FORCE_DUMP, newton=newton)
        if lists == "auto":
            assert LAMMPS_LIST in res.check().stdout and reason in res.stdout
        elif lists == "own":
            assert res.returncode != 0
            assert "neigh own is not possible with" in res.output and reason in res.output
        else:
            res.check()
    auto, lammps_list = (read_dump(tmp_path / k / "forces.dump") for k in ("auto", "lammps"))
    for k in ("fx", "fy", "tqz"):
        assert np.array_equal(auto[k], lammps_list[k]), k


DYNAMIC = HEADER.replace("atom_style sphere", "atom_style sphere 1")


def test_grains_growing_within_the_cutoff(lammps, tmp_path):
    """Every grain shrinks to 0.85 (fix adapt), then grows at step 21 to 0.99, below the
    largest diameter at the start, which sets the neighbour cutoff; LAMMPS's displacement check
    (skin 0.1) decides the rebuilds. The own list reaches as far as LAMMPS's cutoff, not just
    the radii at its last build (which would miss the pairs closer than 2^(1/6) 0.99 but
    farther than 2^(1/6) 0.85 + skin), so the runs agree."""
    grow = (
        "neighbor 0.1 bin\n"
        'variable d equal "0.85 + 0.14*(step > 20)"\n'
        "fix grow grains adapt 1 atom diameter v_d\n"
    )
    steps = grow + "run 200\n" + FORCE_DUMP
    run(lammps, tmp_path, "lammps", with_list("lammps") + steps, header=DYNAMIC).check()
    run(lammps, tmp_path, "own", with_list("own") + steps, header=DYNAMIC).check()
    same_state(tmp_path, "lammps", "own")


def test_an_atom_growing_past_the_cutoff_stops_the_run(lammps, tmp_path):
    """The ghosts and the neighbour cutoff are set by the radii at the run's start: a grain
    grown beyond (fix adapt) would lose contacts, so the list stops the run and says so."""
    grow = (
        "variable d equal ramp(1.0,1.05)\nfix grow grains adapt 1 atom diameter v_d\n"
        "neigh_modify check no\nrun 50\n"
    )
    res = run(lammps, tmp_path, "grow", with_list("auto") + grow, header=DYNAMIC)
    assert res.returncode != 0
    assert "beyond the neighbour cutoff" in res.output and "start a new run" in res.output


def test_write_restart_between_chunks_of_a_run(lammps, tmp_path):
    """write_restart initialises LAMMPS and moves atoms between the chunks of a 'run every'
    (which skips the set-up after the first chunk): the list is rebuilt from the ghosts it
    leaves, and the run is LAMMPS's list's to round-off. (Chunks change a run by themselves,
    whatever the list: the fixes see the end of a run between them.)"""
    chunks = 'run 200 every 50 "write_restart chunk.restart"\n' + FORCE_DUMP
    run(lammps, tmp_path, "lammps", with_list("lammps") + chunks).check()
    assert OWN_LIST in run(lammps, tmp_path, "own", with_list("own") + chunks).check().stdout
    same_state(tmp_path, "lammps", "own")


@pytest.mark.parametrize("pre", ["yes", "no"])
def test_atoms_deleted_without_reneighbouring_stop_the_run(lammps, tmp_path, pre):
    """After delete_atoms, 'run ... pre no' leaves LAMMPS's ghosts and lists as they were until
    LAMMPS next reneighbours (here not before 5 steps): the own list cannot be rebuilt from
    them, and the run stops saying so; 'pre yes' runs."""
    body = (
        "neigh_modify delay 5 every 5 check yes\nrun 10\n"
        "group gone id 500\ndelete_atoms group gone compress no\n"
    )
    res = run(lammps, tmp_path, pre, with_list("auto") + body + f"run 10 pre {pre}\n")
    if pre == "yes":
        res.check()
    else:
        assert res.returncode != 0
        assert "deleted without LAMMPS reneighbouring" in res.output
        assert "use 'pre yes'" in res.output
