# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""fix flow/field: every sum of every bin against an independent binning of a per-step,
full-precision dump of the same run (both height modes); summed over x and phase with the
levels' bins, fix flow/strata's level flows and counts of the same run; the levels' impulses and
transfers against the dump, and their momentum balance closing in a steady state (and not
without one of its parts); 1 and 2 MPI ranks; a run
continued from a restart file equal to the unsplit run; and its bad arguments."""

import numpy as np
import pytest
from lammps.formats import AvgChunkFile

from analysis import engines, flow_field, lammps_files, parameters
from tests.support import decks, scene
from tests.support.field import (
    balance_frames,
    bin_frames,
    block_momentum_changes,
    check_steady_balance,
)
from tests.support.scene import DUMPS, LAMMPS_ENGINES

# 60 grains, 6 cycles of 400 steps, blocks of 2 cycles
FIELD_SCENE = dict(s=10, h=2, width=30, cycles=6, equilibrate=2, blocks=2)
N = parameters.steps_per_cycle(0.5, scene.DEFAULTS["dt"])

# the levels' grid (dz, nlevels of the deck), 5 bins across a tooth, 8 phases, every step, with
# the balance's forces; and
# a grid of heights above the moving base, every 4th step
FIELD_FIXES = """fix levels_field grains flow/field ${steps_per_cycle} 0.0 $(v_width/v_s) 5 &
    ${dz} ${nlevels} 8 equilibrate ${equilibrate} cycles ${cycles} blocks ${blocks} every 1 &
    forces base_contact file ${out}/field.json
fix moving_field grains flow/field ${steps_per_cycle} 0.0 $(v_width/v_s) 3 0.7 9 5 &
    equilibrate ${equilibrate} cycles ${cycles} blocks 4 every 4 height moving amplitude ${A} &
    file ${out}/moving.json
"""


@pytest.fixture(scope="module")
def field_run(tmp_path_factory):
    cwd = tmp_path_factory.mktemp("field_run")
    scene.run_scene(cwd, scene.deck_text(before_run=DUMPS + FIELD_FIXES), **FIELD_SCENE).check()
    return cwd


def test_field_matches_binning_of_the_dump(field_run):
    frames = lammps_files.read_dump_frames(field_run / "grains.dump")
    v = FIELD_SCENE
    w = v["width"] / v["s"]
    field = flow_field.Field.load(field_run / "field.json")
    meta = field.meta
    assert meta["status"] == "finished" and meta["finished"] is True
    assert meta["blocks_done"] == v["blocks"] and meta["grains"] == 60
    nl = scene.summary(field_run)["parameters"]["nlevels"]
    assert field.sums.shape == (v["blocks"], 8, 8, nl, 5)
    expected = bin_frames(frames, N, w, 5, 1.2, nl, 8, v["equilibrate"], v["cycles"], v["blocks"])
    assert np.allclose(field.sums, expected, rtol=1e-12, atol=1e-10)
    # the scene exercises what is compared: grains in many bins, of every phase
    assert (field["count"].sum(axis=0) > 0).sum() > 100
    assert np.all(field["count"].sum(axis=(0, 2, 3)) > 0)
    assert meta["phase_steps"] == [50] * 8
    per_block = (v["cycles"] - v["equilibrate"]) // v["blocks"] * N * 60
    assert meta["total"] == [per_block] * v["blocks"]
    assert np.allclose(field["count"].sum(axis=(1, 2, 3)) + meta["above"], per_block)


def test_moving_height_matches_binning_of_the_dump(field_run):
    frames = lammps_files.read_dump_frames(field_run / "grains.dump")
    v = FIELD_SCENE
    field = flow_field.Field.load(field_run / "moving.json")
    assert field.meta["grid"]["height"] == "moving" and field.sums.shape == (4, 8, 5, 9, 3)
    w = v["width"] / v["s"]
    expected = bin_frames(
        frames, N, w, 3, 0.7, 9, 5, v["equilibrate"], v["cycles"], 4, every=4, amplitude=1.0
    )
    assert np.allclose(field.sums, expected, rtol=1e-12, atol=1e-10)
    assert field.meta["above"] and min(field.meta["above"]) > 0  # the top bin is exceeded


def test_summed_field_gives_the_level_flows_of_flow_strata(field_run):
    """The same run's fix flow/strata block file: per block and level the field summed over x
    and phase has its mean vx and grain number."""
    field = flow_field.Field.load(field_run / "field.json")
    strata = AvgChunkFile(str(field_run / "strata.dat"))
    v = flow_field.level_flows(field)
    n = flow_field.level_counts(field)
    compared = 0
    for l, chunk in enumerate(strata.chunks):
        assert np.allclose(n[:, l], chunk["ncount"], rtol=1e-9, atol=1e-12), l
        occupied = np.asarray(chunk["ncount"]) > 0
        assert np.allclose(v[occupied, l], np.asarray(chunk["vx"])[occupied], rtol=1e-9, atol=1e-12)
        compared += occupied.sum()
    assert compared >= 8


def test_forces_match_the_dump(field_run):
    """The levels' impulses (fx dt at every step) and momentum transfers redone from the dump;
    the base's impulse summed over the levels is the grains' total (the contacts between grains
    cancel in the sum), while level by level the contacts between levels are not negligible;
    and per block and level they are the change of the level's momentum."""
    frames = lammps_files.read_dump_frames(field_run / "grains.dump")
    v = FIELD_SCENE
    field = flow_field.Field.load(field_run / "field.json")
    nl = field.grid["nz"]
    assert field.forces.shape == (v["blocks"], 3, 8, nl + 1)
    assert field.meta["forces"]["fix"] == "base_contact"
    assert flow_field.Field.load(field_run / "moving.json").forces is None
    dt = field.meta["dt_used"]
    expected = balance_frames(frames, N, dt, 1.2, nl, 8, v["equilibrate"], v["cycles"], v["blocks"])
    impulse, base, transfer = (field.forces[:, k] for k in range(3))
    scale = np.abs(impulse).max()
    assert np.allclose(impulse, expected[:, 0], rtol=0, atol=1e-10 * scale)
    assert np.allclose(transfer, expected[:, 1], rtol=1e-12, atol=1e-12)
    assert np.allclose(base.sum(axis=-1), impulse.sum(axis=-1), rtol=0, atol=1e-10 * scale)
    # Newton's second law, level by level: over a block, impulses and transfers are the change
    # of the level's horizontal momentum between the block's first and last minima (levels
    # assigned there), to round-off
    changes = block_momentum_changes(
        frames[1], N, 1.2, nl, v["equilibrate"], v["cycles"], v["blocks"]
    )
    for b, change in enumerate(changes):
        measured = (impulse[b] + transfer[b]).sum(axis=0)
        assert np.allclose(measured, change, rtol=0, atol=1e-9 * np.abs(change).max()), b
        assert np.abs(change).max() > 0.1
    # the scene exercises it: grains change level, the base pushes several levels, and the
    # contacts between levels carry force
    assert (transfer != 0).sum() > 4
    assert (np.abs(base.sum(axis=(0, 1))) > 1e-3 * scale).sum() >= 2
    assert np.abs(impulse - base).max() > 0.01 * scale


# 60 grains, 80 measured cycles in 40 blocks: a steady state (the first 20 cycles discarded)
BALANCE_SCENE = dict(s=10, h=2, width=30, cycles=100, equilibrate=20, blocks=40)


@pytest.mark.parametrize("engine", LAMMPS_ENGINES)
def test_the_momentum_balance_of_every_level_closes(engine, tmp_path):
    """In a steady state each level's horizontal momentum does not grow: the mean over blocks of
    the force on its grains from the other levels' contacts, the base's contacts and the
    transfers at the reassignments is zero within 3 standard errors of the block means (the
    sum of a block is the level's momentum change over it, bounded), in every level holding
    grains. Left out, each of the three parts breaks it by more than 5 errors in some level
    (measured: 7.7 without the transfers, 14.7 without the base, 13.5 without the contacts).
    The plane stresses say the same: contact + transfer stress across the plane below a level
    is the base's force on the levels above it, per unit length. On the launcher and in the
    PLUGIN host (fix base/contact found and read inside the loaded plugin)."""
    scene.needs(engine)
    deck = scene.deck_text(before_run=FIELD_FIXES.split("fix moving_field")[0])
    scene.run_scene(tmp_path, deck, engine=engine, **BALANCE_SCENE).check()
    check_steady_balance(flow_field.Field.load(tmp_path / "field.json"), BALANCE_SCENE["blocks"])


def test_one_and_two_ranks_agree(tmp_path):
    """Over 4 cycles the 1- and 2-rank trajectories differ by round-off only (grains cross
    between the ranks within a cycle: tests/plugin/test_fix_flow_strata.py shows it on this
    scene), so every count agrees exactly and every sum to 1e-8 of the quantity's largest sum
    (measured: 4e-10 .. 1e-9; the trajectories part by ~1e-10 a step and chaos grows it)."""
    v = dict(s=20, h=2, width=60, cycles=4, equilibrate=1, blocks=3)
    deck = scene.deck_text(before_run=FIELD_FIXES.replace("blocks 4", "blocks 3"))
    scene.run_scene(tmp_path / "np1", deck, **v).check()
    two = scene.run_scene(tmp_path / "np2", deck, np=2, **v).check()
    assert "2 by 1 by 1 MPI processor grid" in two.stdout
    for name in ("field.json", "moving.json"):
        a = flow_field.Field.load(tmp_path / "np1" / name)
        b = flow_field.Field.load(tmp_path / "np2" / name)
        assert np.array_equal(a["count"], b["count"]), name
        for q in range(8):
            scale = np.abs(a.sums[:, q]).max()
            assert np.allclose(a.sums[:, q], b.sums[:, q], rtol=0, atol=1e-8 * scale), (name, q)
        assert a["count"].sum() > 0
        if a.forces is not None:
            scale = np.abs(a.forces).max()
            assert np.allclose(a.forces, b.forces, rtol=0, atol=1e-8 * scale), name


# restart: a restart file every cycle; a run continued from the one mid-block (step 2000)
RESTART_SCENE = dict(FIELD_SCENE, restart_every=1, restarts="all")


def test_resumed_run_continues_exactly(tmp_path):
    """The resumed run reproduces, to round-off, the run split at the same step in one process
    (a run boundary recomputes the forces: tests/plugin/test_fix_flow_strata.py says why the
    unsplit run differs after it); the block finished before the restart is the unsplit run's,
    exactly: the finished blocks and the partial sums come from the restart file, the height
    bins of the current cycle from its per-atom data."""
    scene.run_scene(tmp_path / "full", scene.deck_text(FIELD_FIXES), **RESTART_SCENE).check()
    split = scene.deck_text(FIELD_FIXES + "run 2000\n")
    scene.run_scene(tmp_path / "split", split, **RESTART_SCENE).check()
    restart = tmp_path / "full" / "restart.2000"
    assert restart.exists()
    scene.run_scene(
        tmp_path / "resumed",
        scene.deck_text(FIELD_FIXES),
        resume="yes",
        restart_file=restart,
        **RESTART_SCENE,
    ).check()
    for name in ("field.json", "moving.json"):
        full, s, r = (
            flow_field.Field.load(tmp_path / run / name) for run in ("full", "split", "resumed")
        )
        assert r.meta["finished"] is True and r.blocks_done == s.blocks_done
        assert np.array_equal(r.sums[0], full.sums[0]), name  # finished before the restart
        assert np.array_equal(r["count"], s["count"]), name
        assert np.allclose(r.sums, s.sums, rtol=1e-10, atol=1e-10), name
        if r.forces is not None:
            assert np.array_equal(r.forces[0], full.forces[0]), name
            assert np.allclose(r.forces, s.forces, rtol=1e-10, atol=1e-10), name
        assert not np.array_equal(r.sums[-1], full.sums[-1])  # the run boundary is seen


def test_forces_read_before_the_base_computes_them_are_refused(tmp_path):
    """A fix base/contact defined after the field's would compute the base's forces after the
    field has read them: an ERROR."""
    again = "unfix base_contact\nfix base_contact grains base/contact base_motion\n"
    res = scene.run_scene(tmp_path, scene.deck_text(before_run=FIELD_FIXES + again), **FIELD_SCENE)
    assert res.returncode != 0
    assert "must be defined after fix base/contact base_contact" in res.output


def test_a_fix_defined_mid_measurement_is_refused(tmp_path):
    """Without its restart data the fix would miss the block's first steps: it stops."""
    deck = scene.deck_text(before_run="run 1000\n" + FIELD_FIXES)
    res = scene.run_scene(tmp_path, deck, **FIELD_SCENE)
    assert res.returncode != 0
    assert "after the measurement began (step 800)" in res.output


# ---------------------------------------------------------------------------------------------
# bad arguments: an ERROR naming the argument, its value and what is allowed, before any output


def deck(args, group="grains"):
    """One grain under the fix 'flow/field ARGS' on a group (grains, or none: empty)."""
    return decks.one_grain_deck(f"group none empty\nfix field {group} flow/field {args}\n")


GOOD = "10 0.0 2.5 4 1.0 6 2 equilibrate 0 cycles 2 blocks 1 every 1 file f.json"
MEASURED = "10 0.0 2.5 4 1.0 6 2 equilibrate 1 cycles 2 blocks 1 every 1 file f.json"
BAD_ARGUMENTS = {
    "too few": ("10 0.0 2.5 4 1.0 5", "Illegal fix flow/field command: expected fix ID group"),
    "N": (
        "0 0.0 2.5 4 1.0 5 2 file f.json",
        "N (steps per base cycle) = 0 is not allowed; it must be an integer in [1, 1000000000]",
    ),
    "y0": ("10 inf 2.5 4 1.0 5 2 file f.json", "y0 = inf is not allowed"),
    "w": (
        "10 0.0 0 4 1.0 5 2 file f.json",
        "w (tooth width) = 0 is not allowed; it must be a finite number in (0, inf)",
    ),
    "nx": (
        "10 0.0 2.5 0 1.0 5 2 file f.json",
        "nx (bins across a tooth) = 0 is not allowed; it must be an integer in [1, 10000]",
    ),
    "dz": ("10 0.0 2.5 4 -1 5 2 file f.json", "dz (bin height) = -1 is not allowed"),
    "nz": ("10 0.0 2.5 4 1.0 1.5 2 file f.json", "nz (height bins) = 1.5 is not allowed"),
    "nphase": (
        "10 0.0 2.5 4 1.0 5 6 every 2 file f.json",
        "nphase = 6 must not exceed the 5 steps sampled per cycle",
    ),
    "every": ("10 0.0 2.5 4 1.0 5 1 every 3 file f.json", "every = 3 does not divide N = 10"),
    "every range": ("10 0.0 2.5 4 1.0 5 1 every 0 file f.json", "every = 0 is not allowed"),
    "equilibrate": (
        "10 0.0 2.5 4 1.0 5 2 every 1 file f.json cycles 2 equilibrate 2",
        "equilibrate = 2 must be smaller than cycles = 2",
    ),
    "blocks": (
        "10 0.0 2.5 4 1.0 5 2 every 1 file f.json cycles 5 equilibrate 0 blocks 2",
        "blocks = 2 does not divide the 5 measured cycles",
    ),
    "height": (GOOD + " height top", "height = top is not allowed; it must be cycle or moving"),
    "moving without amplitude": (
        GOOD + " height moving",
        "height moving needs the base's amplitude",
    ),
    "amplitude without moving": (GOOD + " amplitude 1", "amplitude is the moving base's"),
    "amplitude": (GOOD + " height moving amplitude -1", "amplitude = -1 is not allowed"),
    "no file": ("10 0.0 2.5 4 1.0 5 2 every 1", "file = '' must be given and end in .json"),
    "file suffix": (
        "10 0.0 2.5 4 1.0 5 2 every 1 file f.npy",
        "file = 'f.npy' must be given and end",
    ),
    "forces of another fix": (MEASURED + " forces nve", "forces = nve is not the ID of a fix base"),
    "forces from the first step": (GOOD + " forces nve", "forces needs equilibrate >= 1"),
    "forces moving": (
        MEASURED + " height moving amplitude 1 forces nve",
        "forces needs height cycle",
    ),
    "keyword without value": (GOOD + " cycles", "keyword cycles needs a value"),
    "unknown keyword": (GOOD + " sample 5", "unknown keyword sample"),
}


@pytest.mark.parametrize("engine", LAMMPS_ENGINES)
def test_good_arguments_run_on_every_lammps_engine(engine, tmp_path):
    """The launcher's built-in styles and the plugin loaded into its PLUGIN host."""
    scene.needs(engine)
    engines.run_lammps(deck(GOOD), tmp_path, engine=engine).check()
    field = flow_field.Field.load(tmp_path / "f.json")
    assert field.meta["finished"] is True and field["count"].sum() == 20


@pytest.mark.parametrize("case", list(BAD_ARGUMENTS))
def test_bad_arguments(lammps, case):
    args, message = BAD_ARGUMENTS[case]
    res = lammps(deck(args))
    assert res.returncode != 0
    error = next(l for l in res.output.splitlines() if l.startswith("ERROR"))
    assert "fix flow/field" in error and message in error, error
    assert "AFTER THE RUN" not in res.stdout and not (res.cwd / "f.json").exists()


def test_group_without_atoms_is_refused(lammps):
    res = lammps(deck(GOOD, group="none"))
    assert res.returncode != 0 and "group none has no atoms" in res.output


def test_good_arguments_run(lammps, tmp_path):
    """The deck of the refusals with good arguments runs and writes a finished field."""
    res = lammps(deck(GOOD)).check()
    assert "AFTER THE RUN" in res.stdout
    field = flow_field.Field.load(tmp_path / "run" / "f.json")
    assert field.meta["finished"] is True and field.sums.shape == (1, 8, 2, 6, 4)
    assert field["count"].sum() == 20  # one grain, steps 1..20 (it stays at y = 5, below z = 6)
