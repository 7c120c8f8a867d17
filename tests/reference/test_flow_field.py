# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""sawtooth-ref --field yes: every sum of every bin against an independent binning of the run's
own trajectory of every step (both height modes); summed over x and phase with the levels'
bins, the run's level flows and counts (strata.dat); with --field_forces yes the levels'
impulses and transfers against the trajectory, Newton's second law per level and block and
his third over the levels, and the balance closing in a steady state; no field files without
the option; bad field options refused."""

import numpy as np
import pytest
from lammps.formats import AvgChunkFile

from analysis import flow_field
from analysis.kernel_files import read_kernel_frames
from tests.reference import kernel
from tests.support.field import (
    balance_frames,
    bin_frames,
    block_momentum_changes,
    check_steady_balance,
)

N = kernel.STEPS_PER_CYCLE
SCENE = dict(s=10, h=2, width=30, cycles=6, equilibrate=2, blocks=2)
GRID = dict(field_nx=5, field_nz=14, field_nphase=8)
EVERY = {"cycle": 1, "moving": 4}  # steps between samples


def frames_of(out):
    """The trajectory's grains as arrays (step, grain); masses d^2 (docs/model.md)."""
    frames = read_kernel_frames(out / "trajectory.txt", out / "final.data")
    steps = np.array([s for s, _ in frames])
    grains = [f["type"] == 1 for _, f in frames]
    g = {
        c: np.array([f[c][k] for (_, f), k in zip(frames, grains)]) for c in ("x", "y", "vx", "vy")
    }
    g["mass"] = np.array([(2.0 * f["radius"][k]) ** 2 for (_, f), k in zip(frames, grains)])
    return steps, g


@pytest.fixture(scope="module")
def field_runs(tmp_path_factory):
    """The scene in both height modes, with a trajectory of every step: height -> directory."""
    runs = {}
    for height, every in EVERY.items():
        out = runs[height] = tmp_path_factory.mktemp(f"field_{height}")
        # the levels' field measures the balance too, with the forces of step 0 written
        balance = dict(field_forces="yes", dump_forces=out / "forces0.txt")
        res = kernel.run(
            out,
            field="yes",
            field_height=height,
            field_every=every,
            trajectory=out / "trajectory.txt",
            every=1,
            write_data=out / "final.data",
            **(balance if height == "cycle" else {}),
            **SCENE,
            **GRID,
        )
        assert res.returncode == 0, res.stderr[-2000:]
    return runs


@pytest.mark.parametrize("height", ["cycle", "moving"])
def test_field_matches_binning_of_the_trajectory(field_runs, height):
    out = field_runs[height]
    field = flow_field.Field.load(out)
    assert field.meta["engine"] == "reference" and field.meta["finished"] is True
    assert field.meta["grid"]["height"] == height
    assert field.sums.shape == (2, 8, 8, 14, 5)
    expected = bin_frames(
        frames_of(out),
        N,
        3.0,
        5,
        1.2,
        14,
        8,
        SCENE["equilibrate"],
        SCENE["cycles"],
        SCENE["blocks"],
        every=EVERY[height],
        amplitude=1.0 if height == "moving" else None,
    )
    assert np.allclose(field.sums, expected, rtol=1e-12, atol=1e-9)
    assert (field["count"].sum(axis=0) > 0).sum() > 100


def test_summed_field_gives_the_level_flows(field_runs):
    out = field_runs["cycle"]  # the levels are assigned at the base minimum
    field = flow_field.Field.load(out)
    strata = AvgChunkFile(str(out / "strata.dat"))
    v, n = flow_field.level_flows(field), flow_field.level_counts(field)
    compared = 0
    for l, chunk in enumerate(strata.chunks[:14]):
        assert np.allclose(n[:, l], chunk["ncount"], rtol=1e-9, atol=1e-12), l
        occupied = np.asarray(chunk["ncount"]) > 0
        assert np.allclose(v[occupied, l], np.asarray(chunk["vx"])[occupied], rtol=1e-9, atol=1e-12)
        compared += occupied.sum()
    assert compared >= 8


def with_forces(out, steps, g):
    """The trajectory's grains with fx at every step: f(0) from the --dump_forces file of step
    0, then velocity Verlet undone, f(n) = 2 m (vx(n) - vx(n-1)) / dt - f(n-1)."""
    dump = np.loadtxt(out / "forces0.txt", ndmin=2)
    ids = read_kernel_frames(out / "trajectory.txt", out / "final.data")[0][1]
    grain_ids = ids["id"][ids["type"] == 1]
    f0 = dict(zip(dump[:, 0].astype(int), dump[:, 1]))
    dt = flow_field.Field.load(out).meta["dt_used"]
    fx = np.empty_like(g["vx"])
    fx[0] = [f0[int(i)] for i in grain_ids]
    for n in range(1, len(steps)):
        fx[n] = 2.0 * g["mass"][n] * (g["vx"][n] - g["vx"][n - 1]) / dt - fx[n - 1]
    return dict(g, fx=fx)


def test_forces_match_the_trajectory(field_runs):
    """The levels' impulses (fx dt at every step, the minima's steps half to each cycle) and the
    momentum transfers at the minima redone from the trajectory; Newton's third law: the base's
    impulse summed over the levels is the grains' total (contacts within the layer cancel),
    while level by level the contacts between levels carry force; Newton's second law per
    level and block: impulse plus transfer is the change of the level's horizontal momentum
    between the block's first and last minima (the levels assigned there), from the positions
    and velocities of the trajectory at those two steps alone."""
    out = field_runs["cycle"]
    field = flow_field.Field.load(out)
    nz = GRID["field_nz"]
    assert field.forces.shape == (SCENE["blocks"], 3, 8, nz + 1)
    assert field.meta["forces"]["fix"] is None
    assert field.meta["forces"]["axes"] == ["block", "quantity", "phase", "level"]
    assert flow_field.Field.load(field_runs["moving"]).forces is None
    steps, g = frames_of(out)
    impulse, base, transfer = (field.forces[:, k] for k in range(3))
    scale = np.abs(impulse).max()
    # Newton's second law, level by level, from the trajectory's minima
    changes = block_momentum_changes(
        g, N, 1.2, nz, SCENE["equilibrate"], SCENE["cycles"], SCENE["blocks"]
    )
    for b, change in enumerate(changes):
        measured = (impulse[b] + transfer[b]).sum(axis=0)
        assert np.abs(change).max() > 0.1
        assert np.allclose(measured, change, rtol=0, atol=1e-12 * np.abs(change).max()), b
    # Newton's third law: the contacts between grains cancel over the levels
    assert np.allclose(base.sum(axis=-1), impulse.sum(axis=-1), rtol=0, atol=1e-12 * scale)
    # per phase bin, the sums redone from the forces of every step
    expected = balance_frames(
        (steps, with_forces(out, steps, g)),
        N,
        field.meta["dt_used"],
        1.2,
        nz,
        8,
        SCENE["equilibrate"],
        SCENE["cycles"],
        SCENE["blocks"],
    )
    assert np.allclose(impulse, expected[:, 0], rtol=0, atol=1e-9 * scale)
    assert np.allclose(transfer, expected[:, 1], rtol=1e-12, atol=1e-12)
    # the scene exercises it: grains change level, the base pushes several levels, and the
    # contacts between levels carry force
    assert (transfer != 0).sum() > 4
    assert (np.abs(base.sum(axis=(0, 1))) > 1e-3 * scale).sum() >= 2
    assert np.abs(impulse - base).max() > 0.01 * scale


# 60 grains, 80 measured cycles in 40 blocks: a steady state (the first 20 cycles discarded)
BALANCE_SCENE = dict(s=10, h=2, width=30, cycles=100, equilibrate=20, blocks=40)


def test_the_momentum_balance_of_every_level_closes(tmp_path):
    """In a steady state the mean over blocks of each level's force from the other levels'
    contacts, the base's contacts and the transfers is zero within 3 standard errors of the
    block means in every level holding grains, and leaving out any one part breaks it by more
    than 5 errors; the plane stresses: contact + transfer is the base's force on the levels
    above per unit length, within 3 errors."""
    res = kernel.run(tmp_path, field="yes", field_forces="yes", field_nz=14, **BALANCE_SCENE)
    assert res.returncode == 0, res.stderr[-2000:]
    check_steady_balance(flow_field.Field.load(tmp_path), BALANCE_SCENE["blocks"])


def test_no_field_files_without_the_option(tmp_path):
    res = kernel.run(tmp_path, **SCENE)
    assert res.returncode == 0
    assert not (tmp_path / "field.json").exists() and not (tmp_path / "field.npy").exists()
    res = kernel.run(tmp_path, field="yes", **SCENE)
    assert res.returncode == 0
    assert flow_field.Field.load(tmp_path).meta["forces"] is None
    assert not (tmp_path / "field.forces.npy").exists()


BAD = {
    "field_nx": (dict(field_nx=0), "option --field_nx: value '0' is out of range"),
    "field_height": (dict(field_height="top"), "option --field_height: value 'top'"),
    "field_nphase": (
        dict(field_nphase=41),
        "option --field_nphase: value '41' is out of range; allowed: at most the steps sampled "
        "per cycle (steps per cycle / field_every), 40",
    ),
    "field_every": (dict(field_every=7), "option --field_every: value '7' does not divide"),
    "field_blocks": (
        dict(field_blocks=3),
        "option --field_blocks: value '3' does not divide cycles - equilibrate = 4",
    ),
    "field_forces moving": (
        dict(field_forces="yes", field_height="moving"),
        "option --field_forces: value 'yes' needs --field_height cycle",
    ),
    "field_forces from the first step": (
        dict(field_forces="yes", equilibrate=0, blocks=1),
        "option --field_forces: value 'yes' needs --equilibrate >= 1",
    ),
    "field_forces": (dict(field_forces="maybe"), "option --field_forces: value 'maybe'"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_field_options_are_refused(tmp_path, case):
    options, message = BAD[case]
    res = kernel.run(tmp_path / "out", field="yes", **dict(SCENE, **options))
    assert res.returncode != 0
    assert message in res.stderr, res.stderr
    assert not (tmp_path / "out" / "field.json").exists()


def test_forces_without_the_field_are_refused(tmp_path):
    res = kernel.run(tmp_path / "out", field_forces="yes", **SCENE)
    assert res.returncode != 0
    assert "option --field_forces: value 'yes' needs --field yes" in res.stderr, res.stderr
    assert not (tmp_path / "out" / "summary.json").exists()
