# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The movie command: its frame and level helpers against the rules of docs/model.md, and one tiny
movie whose level colouring reproduces the level counts that fix flow/strata measured
independently."""

import numpy as np
import pytest

from analysis import movie
from analysis.__main__ import main
from analysis.lammps_files import iter_dump_frames
from analysis.results import Summary


@pytest.mark.parametrize(
    "n, want, every",
    [(200, 25, 8), (200, 30, 5), (667, 20, 29), (7, 3, 1), (200, 1, 200), (200, 500, 1)],
)
def test_frame_interval_divides_the_cycle(n, want, every):
    got = movie.frame_interval(n, want)
    assert got == every
    assert n % got == 0 and (n // got >= want or got == 1)


def test_assign_levels_keeps_the_level_for_the_cycle():
    def frame(step, ys):
        return {
            "step": step,
            "id": np.arange(1, len(ys) + 1),
            "type": np.ones(len(ys)),
            "y": np.array(ys),
        }

    frames = [frame(0, [0.5, 3.0]), frame(5, [2.9, 0.1]), frame(10, [2.9, 0.1])]
    levels = movie.assign_levels(frames, 10, 0.0, 1.2)
    assert levels[0] == {1: 0, 2: 2} and levels[1] == {1: 0, 2: 2}
    assert levels[2] == {1: 2, 2: 0}
    with pytest.raises(ValueError, match="base minimum"):
        movie.assign_levels([frame(3, [1.0])], 10, 0.0, 1.2)


def test_tiny_movie_levels_match_the_fix(tmp_path):
    out = tmp_path / "m"
    rc = main(
        [
            "movie",
            "--s",
            "10",
            "--h",
            "3",
            "--width",
            "12",
            "--equilibrate",
            "4",
            "--measure",
            "2",
            "--shown",
            "2",
            "--frames-per-cycle",
            "4",
            "--format",
            "gif",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    gif = out / "movie.gif"
    from PIL import Image

    with Image.open(gif) as im:
        frames_in_movie = im.n_frames
    frames = [
        dict(columns, step=step) for step, columns in iter_dump_frames(out / "trajectory.dump")
    ]
    summary = Summary.load(out)
    steps_per_cycle = summary.protocol["steps_per_cycle"]
    every = movie.frame_interval(steps_per_cycle, 4)
    # frames from the first measured base minimum to the end of the run, both included
    assert [f["step"] for f in frames] == list(
        range(4 * steps_per_cycle, 6 * steps_per_cycle + 1, every)
    )
    assert frames_in_movie == len(frames)
    # levels are constant within a cycle, so the frame average over the measured cycles equals
    # the fix's per-step average count of each level exactly
    levels = movie.assign_levels(frames, steps_per_cycle, 0.0, float(summary.parameters["dz"]))
    measured = [lv for f, lv in zip(frames, levels) if f["step"] < 6 * steps_per_cycle]
    for l in summary.data["levels"]:  # every level, also those the fix found empty
        mean = np.mean([sum(v == l["level"] for v in lv.values()) for lv in measured])
        assert mean == pytest.approx(l["count"], abs=1e-9), l


def test_bad_arguments_exit_2(tmp_path, capsys):
    assert main(["movie", "--shown", "0", "--out", str(tmp_path)]) == 2
    assert "--shown must be an integer >= 1" in capsys.readouterr().err
    assert main(["movie", "--shown", "5", "--measure", "4", "--out", str(tmp_path)]) == 2
    assert "--shown (5) must not exceed --measure (4)" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())
