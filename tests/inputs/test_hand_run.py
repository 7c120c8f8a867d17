# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A hand run of the scene deck is safe to type: the README's command, run in a copy of the
repository, leaves nothing there but its run directory runs/ (ignored by git), log.lammps
included; started from another directory the launcher finds the deck's includes, and another
LAMMPS stops saying how to give them; a finished run keeps only its last restart file."""

import re
import shutil
import subprocess

import pytest

from analysis import engines, results
from tests.support import commands

REPO = engines.REPO


def git(*args, cwd):
    return subprocess.run(
        ["git", "-c", "user.name=test", "-c", "user.email=test@example.org", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        check=True,
    ).stdout


def readme_hand_run() -> list:
    """The words of the README's hand-run command (the first lmp_sawtooth line)."""
    text = (REPO / "README.md").read_text()
    m = re.search(r"^    (build/bin/lmp_sawtooth -in inputs/in\.sawtooth[^\n]*)$", text, re.M)
    assert m, "README.md has no hand-run command 'build/bin/lmp_sawtooth -in inputs/in.sawtooth'"
    return m.group(1).split()


@pytest.fixture
def copy(tmp_path):
    """The repository's tracked files as they are now, committed in a fresh repository."""
    dest = tmp_path / "sawtooth"
    files = git("ls-files", "-z", cwd=REPO).split("\0")
    for f in filter(None, files):
        src = REPO / f
        if src.is_file():
            (dest / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / f)
    git("init", "-q", cwd=dest)
    git("add", "-A", cwd=dest)
    git("commit", "-q", "-m", "copy", cwd=dest)
    return dest


def run(words, cwd, timeout=600):
    return commands.run(words, cwd=cwd, timeout=timeout, env=engines.mpi_env())


def test_readme_command_leaves_nothing_but_its_run_directory(copy):
    words = readme_hand_run()
    words[0] = engines.paths()["launcher"]  # the build of this checkout, not the copy's
    res = run(words, copy)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    status = git("status", "--porcelain", "--ignored", "--untracked-files=all", cwd=copy)
    left = [line[3:] for line in status.splitlines()]
    assert left and all(p.startswith("runs/scene/") for p in left), status
    assert not git("status", "--porcelain", cwd=copy), "the run left untracked files"
    out = copy / "runs" / "scene"
    summary = results.Summary.load(out).data
    assert summary["finished"]
    log = (out / "log.lammps").read_text()
    assert log.startswith("LAMMPS (") and "Total wall time" in log
    assert "Log file: runs/scene/log.lammps (no -log on the command line)" in res.stdout
    # a finished run keeps its last restart file only (restarts last, the default)
    steps = summary["steps_per_cycle"]
    cycles = int(words[words.index("cycles") + 1])
    assert sorted(p.name for p in out.glob("restart.*")) == [f"restart.{steps * cycles}"]


SMALL = ["-var", "s", "10", "-var", "h", "1", "-var", "width", "20"]
SMALL += ["-var", "cycles", "4", "-var", "equilibrate", "2", "-var", "blocks", "2"]


def test_launcher_finds_the_decks_includes_from_anywhere(tmp_path):
    res = run(
        [engines.paths()["launcher"], "-in", REPO / "inputs" / "in.sawtooth", *SMALL], tmp_path
    )
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs"]
    assert (tmp_path / "runs" / "scene" / "summary.json").exists()


def test_another_lammps_says_how_to_give_the_includes(tmp_path):
    host = next(iter(engines.paths()["hosts"].values()))
    res = run(
        [host["lmp"], "-in", REPO / "inputs" / "in.sawtooth", "-var", "plugin", host["plugin"]]
        + SMALL,
        tmp_path,
    )
    assert res.returncode != 0
    errors = [l for l in res.stdout.splitlines() if l.startswith("ERROR")]
    assert errors == [
        "ERROR: in.sawtooth: no inputs/setup.lmp here: give -var inputs /path/to/inputs (the "
        "directory of in.sawtooth)"
    ], (res.stdout[-2000:] + res.stderr[-2000:])
    assert not (tmp_path / "runs").exists()


def test_an_explicit_log_stays_where_the_command_line_put_it(tmp_path):
    res = run(
        [engines.paths()["launcher"], "-in", REPO / "inputs" / "in.sawtooth", "-log", "my.log"]
        + SMALL
        + ["-var", "out", "run"],
        tmp_path,
    )
    assert res.returncode == 0, res.stdout[-2000:]
    assert (tmp_path / "my.log").read_text().startswith("LAMMPS (")
    assert not (tmp_path / "run" / "log.lammps").exists() and "Log file:" not in res.stdout
