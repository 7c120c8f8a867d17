# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Resuming a sweep killed while it runs (SIGKILL and SIGTERM): no finished point is lost, rerun
or duplicated, the unfinished point is wiped and redone, no engine outlives the sweep, and the
final tables equal those of an uninterrupted sweep (same seeds, serial points: identical)."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from analysis.results import Summary

sys.path.insert(0, str(Path(__file__).resolve().parent))  # helpers, any import mode
from test_sweep import (
    REPO,
    point_dirs,
    processes_in,
    read_csv,
    run_sweep,  # noqa: E402
    sweep_cmd,
    without,
)

# four points of about a second each (one worker), so that the sweep can be caught between them
GRID = ["--grid", "s=5,10,20,40"]
SET = ["--set", "f=1.0", "width=30", "h=2", "cycles=20", "equilibrate=2", "blocks=2"]


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("uninterrupted") / "sweep"
    run_sweep(*GRID, *SET, "--out", out, "--quiet", check=0)
    return read_csv(out / "results.csv"), (out / "profiles.csv").read_text()


def snapshot(out):
    """For each point with a marker: mtimes of its marker, point.json and summary.json."""
    snap = {}
    for d in point_dirs(out):
        if (d / "done.json").exists():
            snap[d.name] = tuple(
                (d / f).stat().st_mtime_ns for f in ("done.json", "point.json", "summary.json")
            )
    return snap


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM], ids=["SIGKILL", "SIGTERM"])
def test_resume_after_kill(tmp_path, uninterrupted, sig):
    out = tmp_path / "sweep"
    proc = subprocess.Popen(
        sweep_cmd(*GRID, *SET, "--out", out, "--quiet"),
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.time() + 120
    while not (out / "points").exists() or not any(
        (d / "done.json").exists() for d in point_dirs(out)
    ):
        assert (
            proc.poll() is None
        ), f"the sweep ended before the first point was seen:\n{proc.communicate()}"
        assert time.time() < deadline
        time.sleep(0.01)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == (-9 if sig == signal.SIGKILL else 128 + sig), stderr

    time.sleep(0.5)
    assert processes_in(out) == [], "an engine outlived the sweep"
    before = snapshot(out)
    assert 1 <= len(before) < 4, f"kill should land after the first and before the last: {before}"
    # what was recorded is whole: each ok row of the table has its marker and a complete summary.
    # The markers are the record: the table is rewritten from them after each point, so a
    # SIGKILL between a marker and that rewrite leaves the table one point behind; SIGTERM lets
    # the sweep rewrite it before it exits.
    rows = read_csv(out / "results.csv")
    assert len(rows) == 4
    ok = {r["dir"] for r in rows if r["status"] == "ok"}
    if sig == signal.SIGTERM:
        assert ok == set(before)
    else:
        assert ok <= set(before) and len(before) - len(ok) <= 1
    for d in point_dirs(out):
        if d.name in before:
            rec = json.loads((d / "done.json").read_text())
            summary = Summary.load(d).data
            # the record keeps the engine's own block value of the run that finished
            assert rec["block_flow"] == summary["overall"]["v"]
            assert summary["blocks_done"] == summary["blocks"]
        elif (d / "point.json").exists():
            (d / "leftover.txt").write_text("must be wiped before the point is redone\n")
    unfinished = [d.name for d in point_dirs(out) if d.name not in before]

    proc2 = run_sweep(*GRID, *SET, "--out", out, "--quiet", check=0)
    assert "4 ok, 0 failed, 0 pending" in proc2.stdout
    after = snapshot(out)
    assert set(after) == {d.name for d in point_dirs(out)} and len(after) == 4
    for name, stamps in before.items():
        assert after[name] == stamps, f"finished point {name} was run again"
    for name in unfinished:
        assert not (out / "points" / name / "leftover.txt").exists()

    results = read_csv(out / "results.csv")
    ref_results, ref_profiles = uninterrupted
    assert [r["point"] for r in results] == ["0", "1", "2", "3"]
    assert without(results, "wall_time") == without(ref_results, "wall_time")
    assert (out / "profiles.csv").read_text() == ref_profiles


def test_rerun_of_finished_sweep_runs_nothing(tmp_path):
    out = tmp_path / "sweep"
    args = [
        "--grid",
        "s=5,10",
        "--set",
        "f=1.0",
        "width=20",
        "h=2",
        "cycles=4",
        "equilibrate=2",
        "blocks=2",
        "--out",
        out,
        "--quiet",
        "--workers",
        "2",
    ]
    run_sweep(*args, check=0)
    before = snapshot(out)
    table = (out / "results.csv").read_text()
    proc = run_sweep(*args, check=0)
    assert "2 ok" in proc.stdout
    assert snapshot(out) == before
    assert (out / "results.csv").read_text() == table
