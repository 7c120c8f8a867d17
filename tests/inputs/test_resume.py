# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Resuming the deck from its restart files: they are written at the block ends; a resumed run
continues the same physics and scene, or stops before any output with an error naming what
differs or what is missing (a restart file of another deck, a path that is no file); resumed from
the final restart it writes the same summary; extended (more cycles, the same block length) it
keeps the finished blocks and series, on every host, serial and on 2 ranks, and has the
statistics of a run made that long (seeds); into the directory of a finished run it keeps that
run's files where it continues it, and starts clean in another's."""

import shutil

import numpy as np
import pytest

from analysis import engines, results
from tests.support import hosts, scene
from tests.support.scene import TINY


@pytest.fixture(scope="module")
def first_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("first")
    scene.run_on("launcher", out, restarts="last", **TINY).check()
    return out


@pytest.mark.parametrize(
    "name, value",
    [
        ("s", 5),
        ("width", 21),
        ("tooth_height", 1.5),
        ("A", 0.8),
        ("f", 0.25),
        ("dt", 0.004),
        ("g", 4.0),
        ("gamma_n", 4.0),
        ("mu", 0.4),
        ("arms", "radius"),
        ("seed", 7),
        ("base", "symmetric"),
        ("mirror", "yes"),
        ("step_limit", 0.2),
        ("dmin", 0.8),
    ],
)
def test_resume_with_other_physics_stops_naming_it(first_run, tmp_path, name, value):
    restart = sorted(first_run.glob("restart.*"), key=lambda p: int(p.suffix[1:]))[0]
    res = scene.run_on(
        "launcher", tmp_path, **dict(TINY, resume="yes", restart_file=restart, **{name: value})
    )
    assert res.returncode != 0
    error = next(l for l in res.output.splitlines() if l.startswith("ERROR"))
    assert f" {name} = " in error and "restart" in error, error
    assert not (tmp_path / "summary.json").exists() and not list(tmp_path.glob("restart.*"))


def test_resume_from_the_final_restart_writes_the_same_summary(first_run, tmp_path):
    first = scene.summary(first_run / "summary.json")
    final_step = first["steps_per_cycle"] * TINY["cycles"]
    final = first_run / f"restart.{final_step}"
    scene.run_on("launcher", tmp_path, **dict(TINY, resume="yes", restart_file=final)).check()
    again = scene.summary(tmp_path / "summary.json")
    assert again["status"] == "finished" and again["finished"] is True
    assert again["overall"] == first["overall"] and again["levels"] == first["levels"]
    assert again["resumed_from_run"] == first["run_id"] != again["run_id"]
    # the cost of the continued run is its own: no step was left to do
    assert again["steps_done"] == 0 and again["first_step"] == again["step"] == final_step


def test_resume_without_restart_file_says_so(tmp_path):
    res = scene.run_on("launcher", tmp_path, **dict(TINY, resume="yes"))
    assert res.returncode != 0 and "restart_file = none" in res.output
    assert "resume yes continues" in res.output
    assert not (tmp_path / "summary.json").exists()


def test_default_restart_files_at_block_ends(tmp_path):
    """restart_every 0 (default): one restart file at the end of each block. With equilibrate
    1 and blocks of 2 cycles the blocks end at cycles 3, 5, 7 (steps 1200, 2000, 2800, the last
    one the end of the run), which is not every 2 cycles from step 0. (The default protocol,
    1000 cycles, equilibrate 100, blocks of 90, is such a case.)"""
    scene.run_scene(
        tmp_path, s=10, h=1, width=30, cycles=7, equilibrate=1, blocks=3, restarts="all"
    ).check()
    names = sorted(p.name for p in tmp_path.glob("restart.*"))
    assert names == ["restart.1200", "restart.2000", "restart.2800"], names


# ---------------------------------------------------------------------------------------------
# a restart file of another deck, a path that is no file


@pytest.mark.parametrize("engine", hosts.MODES)
def test_resume_from_a_restart_of_another_deck_is_refused(engine, tmp_path):
    """A restart file without a fix flow/strata record (another deck wrote it: here the scene of
    s = 5 without the measurement) would run its own base and coefficients under the command
    line's labels: refused, naming the file, before anything is written."""
    other = tmp_path / "other.lmp"
    other.write_text(
        engines.DECK_HEAD + "include ${inputs}/scene.lmp\nwrite_restart ${out}/other.restart\n"
    )
    scene.needs(engine)
    v = {"s": 5, "h": 2, "out": tmp_path}
    engines.run_lammps(other, tmp_path, variables=v, engine=engine).check()
    restart = tmp_path / "other.restart"
    out = tmp_path / "resumed"
    res = scene.run_on(engine, out, **dict(TINY, gamma_n=5, resume="yes", restart_file=restart))
    assert res.returncode != 0
    error = next(l for l in res.output.splitlines() if l.startswith("ERROR"))
    assert (
        f"fix flow/strata: the restart file {restart} holds no fix flow/strata record" in error
    ), error
    assert not (out / "summary.json").exists() and not list(out.glob("restart.*"))


@pytest.mark.parametrize("kind", ["directory", "missing"])
def test_a_restart_path_that_is_no_file_is_refused_naming_it(tmp_path, kind):
    path = tmp_path if kind == "directory" else tmp_path / "restart.400"
    res = scene.run_on("launcher", tmp_path / "run", **dict(TINY, resume="yes", restart_file=path))
    assert res.returncode != 0
    why = "it is a directory" if kind == "directory" else "No such file or directory"
    assert f"restart_file = {path} is not allowed" in res.output and why in res.output
    assert "Created orthogonal box" not in res.output


# ---------------------------------------------------------------------------------------------
# extending a run through its restart file: more cycles, the same block length


EXTENDED = dict(TINY, cycles=6, blocks=4)  # TINY: 4 cycles, 2 of equilibration, blocks of 1


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("engine", hosts.MODES)
def test_an_extension_keeps_the_finished_blocks_and_series(engine, ranks, tmp_path):
    scene.needs(engine)
    first = tmp_path / "first"
    scene.run_on(engine, first, **TINY).check()
    a = results.Summary.load(first)
    final = first / f"restart.{a.data['steps_per_cycle'] * TINY['cycles']}"
    out = tmp_path / "extended"
    v = dict(EXTENDED, resume="yes", restart_file=final)
    scene.run_scene(out, engine=engine, np=ranks, **v).check()
    b = results.Summary.load(out)
    assert b.finished and b.ended_by == "cycles" and b.data["resumed_from_run"] == a.run_id
    assert (b.blocks_done, b.cycles_done, b.data["cycles"], b.parameters["cycles"]) == (4, 6, 6, 6)
    assert b.parameters["blocks"] == 4 and b.block_values[:2] == a.block_values
    sa, sb = a.series(), b.series()
    for column in sa:
        assert (sb[column][:4] == sa[column]).all(), column
    for k, value in enumerate(b.block_values):
        cycle = slice(2 + k, 3 + k)
        assert value == sb["sum_vx"][cycle].sum() / sb["count"][cycle].sum()


def test_a_shorter_run_than_the_restart_s_is_refused(first_run, tmp_path):
    restart = first_run / "restart.1600"  # cycle 4 of 4
    res = scene.run_on(
        "launcher", tmp_path, **dict(TINY, cycles=3, blocks=1, resume="yes", restart_file=restart)
    )
    assert res.returncode != 0
    assert (
        "the restart file holds a run that is 4 cycles long already (step 1600), longer than "
        "cycles = 3"
    ) in res.output, res.output[-1500:]
    assert not (tmp_path / "summary.json").exists()


SEEDS = (1, 2, 3, 4, 5, 6)
LEG = dict(s=10, h=2, width=20, equilibrate=0, cycles=8, blocks=4)  # blocks of 2 cycles


@pytest.fixture(scope="module")
def extensions(tmp_path_factory):
    """Per seed: a run of 8 cycles, its extension to 16 through the final restart file, and the
    run of 16 cycles made from the start; their summaries."""
    root = tmp_path_factory.mktemp("extensions")
    runs = {}
    for seed in SEEDS:
        d = root / str(seed)
        scene.run_scene(d / "half", **dict(LEG, seed=seed)).check()
        restart = d / "half" / f"restart.{8 * 400}"
        twice = dict(LEG, seed=seed, cycles=16, blocks=8)
        scene.run_scene(d / "extended", **dict(twice, resume="yes", restart_file=restart)).check()
        scene.run_scene(d / "straight", **twice).check()
        runs[seed] = {k: scene.summary(d / k) for k in ("half", "extended", "straight")}
    return runs


def test_an_extension_has_the_statistics_of_the_run_made_that_long(extensions):
    """The extended run and the run of twice the cycles share their first half bit for bit; in
    the second half the trajectories part (every run command recomputes the forces with the
    full-step velocities: reliability.md), and the flows they measure there must agree as two
    samples of one distribution: over the seeds, the mean difference within 4 of its standard
    errors (the differences' scatter from seed to seed)."""
    differences = []
    for seed, r in extensions.items():
        half, ext, straight = (r[k]["overall"]["block_values"] for k in r)
        assert ext[:4] == half == straight[:4], seed
        assert ext[4:] != straight[4:], "identical halves: no statistical test"
        differences.append(np.mean(ext[4:]) - np.mean(straight[4:]))
    d = np.array(differences)
    error = d.std(ddof=1) / np.sqrt(len(d))
    assert abs(d.mean()) < 4 * error, (d.mean(), error, d)
    # the scatter of the differences is that of two independent halves, not far beyond it
    halves = np.array(
        [np.mean(r["straight"]["overall"]["block_values"][4:]) for r in extensions.values()]
    )
    assert d.std(ddof=1) < 3 * np.sqrt(2) * halves.std(ddof=1)


# ---------------------------------------------------------------------------------------------
# a resume into the directory of a finished run


def test_a_resume_into_its_own_directory_keeps_its_files(first_run, tmp_path):
    """The run's own directory (its summary names the run the restart continues): nothing is
    removed, the extension goes on beside the files it continues (restarts all: a finished run
    with restarts last keeps only its last restart file)."""
    own = tmp_path / "own"
    shutil.copytree(first_run, own)
    before = {p.name for p in own.iterdir()}
    final = own / "restart.1600"
    extension = dict(EXTENDED, resume="yes", restart_file=final, restarts="all")
    res = scene.run_on("launcher", own, **extension).check()
    assert "removed what an earlier run left" not in res.output
    assert before <= {p.name for p in own.iterdir()}
    s = scene.summary(own)
    assert s["status"] == "finished" and s["blocks_done"] == 4
    assert {"restart.2000", "restart.2400"} <= {p.name for p in own.glob("restart.*")}


def test_a_resume_into_another_run_s_directory_starts_clean(first_run, tmp_path):
    """Another finished run's directory: its files go (they would look like this run's), never
    the restart file read nor other files."""
    other = tmp_path / "other"
    scene.run_on("launcher", other, **dict(TINY, seed=7)).check()
    (other / "notes.txt").write_text("mine\n")
    restart = other / "restart.1600"  # the other run's, kept
    mine = first_run / "restart.1600"
    shutil.copy(mine, other / "continue.restart")
    res = scene.run_on(
        "launcher",
        other,
        **dict(EXTENDED, resume="yes", restart_file=other / "continue.restart"),
    ).check()
    assert "removed what an earlier run left" in res.output
    assert not restart.exists() and (other / "continue.restart").exists()
    assert (other / "notes.txt").read_text() == "mine\n"
    s = scene.summary(other)
    assert s["resumed_from_run"] == scene.summary(first_run)["run_id"] and s["finished"]
