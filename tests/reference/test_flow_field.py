# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""sawtooth-ref --field yes: every sum of every bin against an independent binning of the run's
own trajectory of every step (both height modes); summed over x and phase with the levels'
bins, the run's level flows and counts (strata.dat); no field files without the option; bad
field options refused."""

import numpy as np
import pytest
from lammps.formats import AvgChunkFile

from analysis import flow_field
from analysis.kernel_files import read_kernel_frames
from tests.reference import kernel
from tests.support.field import bin_frames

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
        res = kernel.run(
            out,
            field="yes",
            field_height=height,
            field_every=every,
            trajectory=out / "trajectory.txt",
            every=1,
            write_data=out / "final.data",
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


def test_no_field_files_without_the_option(tmp_path):
    res = kernel.run(tmp_path, **SCENE)
    assert res.returncode == 0
    assert not (tmp_path / "field.json").exists() and not (tmp_path / "field.npy").exists()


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
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_field_options_are_refused(tmp_path, case):
    options, message = BAD[case]
    res = kernel.run(tmp_path / "out", field="yes", **SCENE, **options)
    assert res.returncode != 0
    assert message in res.stderr, res.stderr
    assert not (tmp_path / "out" / "field.json").exists()
