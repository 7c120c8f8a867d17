# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The base moves rigidly and vertically: y = y_rest + A (1 - cos 2 pi f t), v_y = 2 pi f A
sin 2 pi f t, with t = step dt and dt adjusted so that a cycle is N = round(1/(f dt)) whole
steps; lowest at whole cycles; no horizontal motion, no spin. Rest positions come from the
independent polyline model, the time from f and dt alone."""

import math

import numpy as np
import pytest

from analysis import lammps_files, parameters
from tests.support import scene
from tests.support.scene import BASE_EVERY, SHORT
from tests.support.scene import Profile

TOL = 1e-10


def expected_motion(steps, f, dt, A):
    N = parameters.steps_per_cycle(f, dt)
    t = np.asarray(steps, float) * (1.0 / (f * N))
    return A * (1 - np.cos(2 * np.pi * f * t)), 2 * np.pi * f * A * np.sin(2 * np.pi * f * t)


def check_base_frames(steps, b, prof, f, dt, A):
    dy, vy = expected_motion(steps, f, dt, A)
    rest = b["y"][0] - dy[0]
    assert prof.distance(b["x"][0], rest).max() < 1e-9, "rest positions are not the profile"
    assert np.abs(b["y"] - rest[None] - dy[:, None]).max() < TOL
    assert np.abs(b["vy"] - vy[:, None]).max() < TOL
    assert np.abs(scene.periodic_dx(b["x"], b["x"][0][None], prof.L)).max() < 1e-12
    assert not np.any(b["vx"]) and not np.any(b["omegaz"])
    # rigid: every disk has the same displacement at every frame
    disp = b["y"] - rest[None]
    assert np.ptp(disp, axis=1).max() < 1e-12


def test_base_motion_in_short_run(short_run):
    steps, b = short_run.base
    N = short_run.N
    assert N == 400
    assert np.array_equal(steps, np.arange(0, SHORT["cycles"] * N + 1, BASE_EVERY))
    prof = Profile(SHORT["width"], SHORT["s"])
    check_base_frames(steps, b, prof, 0.5, 0.005, 1.0)
    # lowest exactly at whole cycles, highest (2A) at half cycles
    dy = b["y"][:, 0] - b["y"][0, 0]
    whole = steps % N == 0
    half = steps % N == N // 2
    assert np.abs(dy[whole]).max() < 1e-12 and dy[~whole].min() > 1e-3
    assert np.abs(dy[half] - 2.0).max() < 1e-12
    # the rest position is the sawtooth itself (valley at y = 0)
    assert abs(b["y"][0].min()) < 1e-12 and abs(b["y"][0].max() - 2.0) < 1e-12


def test_base_motion_follows_f_A_and_adjusted_dt(tmp_path):
    """f = 0.7: 1/(f dt) = 285.71 -> N = 286 steps, dt_used = 1/(0.7 * 286); A = 0.5."""
    f, A = 0.7, 0.5
    every = 13
    dump = (
        f"dump b base custom {every} ${{out}}/base.dump id x y vx vy omegaz\n"
        "dump_modify b sort id format float %.17g\n"
    )
    res = scene.run_scene(
        tmp_path,
        scene.deck_text(dump),
        s=10,
        h=1,
        width=30,
        f=f,
        A=A,
        cycles=2,
        equilibrate=0,
        blocks=1,
    ).check()
    N = parameters.steps_per_cycle(f, scene.DEFAULTS["dt"])
    assert N == 286
    summ = scene.summary(tmp_path)
    assert summ["steps_per_cycle"] == N
    assert summ["dt_used"] == pytest.approx(1 / (f * N), rel=1e-11)
    steps, b = lammps_files.read_dump_frames(tmp_path / "base.dump")
    assert steps[-1] == 2 * N - (2 * N) % every
    check_base_frames(steps, b, Profile(30, 10), f, 0.005, A)
    assert "Gamma = A (2 pi f)^2 / g = %.4f" % (A * (2 * math.pi * f) ** 2 / 5) in res.stdout


def test_deck_trajectory_dump_option(short_run):
    """-var dump_every 100 writes trajectory.dump every 100 steps with the documented columns
    (id type x y radius vx vy omegaz), sorted by id; its base columns follow the motion law to
    the dump's printed precision."""
    steps, d = lammps_files.read_dump_frames(short_run.cwd / "trajectory.dump")
    header = (short_run.cwd / "trajectory.dump").read_text().splitlines()[8]
    assert header.split()[2:] == ["id", "type", "x", "y", "radius", "vx", "vy", "omegaz"]
    assert np.array_equal(
        steps, np.arange(0, SHORT["cycles"] * short_run.N + 1, SHORT["dump_every"])
    )
    assert np.all(np.diff(d["id"], axis=1) > 0)
    base = d["type"][0] == 2
    dy, vy = expected_motion(steps, 0.5, 0.005, 1.0)
    y = d["y"][:, base]
    assert np.abs(y - y[0][None] - dy[:, None]).max() < 1e-4
    assert np.abs(d["vy"][:, base] - vy[:, None]).max() < 1e-4
    assert (d["type"][0] == 1).sum() == short_run.summary["grains"]
