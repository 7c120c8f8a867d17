# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""What the sweep directory holds and what is read from it: the modes that read a sweep
(--collect, --status, --resubmit) create nothing at a mistyped path; a marker is JSON even when a
run has no error estimate (no bare NaN); the report and --status tell a point whose engine still
runs from one whose engine is gone, from the `process` field of its summary (ENGINE_CONTRACT.md
section 4); relative paths are the caller's."""

import json
import os
import socket
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

import pytest

from analysis import engines
from analysis.sweep import store

sys.path.insert(0, str(Path(__file__).resolve().parent))  # helpers, any import mode
from test_sweep import REPO, TINY, read_csv, run_sweep, sweep_cmd  # noqa: E402


@pytest.mark.parametrize("mode", [["--collect"], ["--status"], ["--resubmit"]])
def test_reading_a_mistyped_directory_creates_nothing(tmp_path, mode):
    out = tmp_path / "no" / "such-sweep"
    proc = run_sweep("--grid", "s=5,10", "--set", *TINY, "--out", out, *mode)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "no sweep there" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "no").exists()


def strict_json(path):
    def refuse(word):
        raise ValueError(f"{path}: {word} is not JSON")

    return json.loads(Path(path).read_text(), parse_constant=refuse)


def test_a_marker_without_an_error_estimate_is_json(tmp_path):
    """One block: the engines write their block error as null; done.json says null too (JSON,
    never NaN), and results.csv leaves the engine's block error empty. The honest error, from the
    run's per-cycle series, exists but says it is no error bar: the run is far too short."""
    out = tmp_path / "sweep"
    one_block = [x for x in TINY if not x.startswith("blocks=")] + ["blocks=1"]
    run_sweep("--grid", "s=5", "--set", *one_block, "--out", out, "--quiet", check=0)
    (row,) = read_csv(out / "results.csv")
    done = strict_json(out / "points" / row["dir"] / "done.json")
    assert done["block_err"] is None and row["block_err"] == ""
    assert all(level["block_err"] is None for level in done["levels"])
    assert done["converged"] is False and row["converged"] in ("False", "false", "0")


def now_iso(offset=0.0):
    moment = datetime.fromtimestamp(time.time() + offset, timezone.utc)
    return moment.isoformat().replace("+00:00", "Z")


def summary_of(pdir, host, pid, updated):
    pdir.mkdir(parents=True, exist_ok=True)
    process = {"host": host, "pid": pid, "started": now_iso(-100), "updated": updated}
    (pdir / "summary.json").write_text(json.dumps({"status": "running", "process": process}))
    return pdir


def a_dead_pid():
    proc = subprocess.Popen(["true"])
    proc.wait()
    return proc.pid


def test_run_state_tells_a_live_run_from_a_dead_one(tmp_path):
    here = socket.gethostname()
    live = summary_of(tmp_path / "a", here, os.getpid(), now_iso())
    assert store.run_state(live).startswith("running (pid")
    gone = summary_of(tmp_path / "b", here, a_dead_pid(), now_iso())
    assert store.run_state(gone).startswith("dead (") and "the process is gone" in store.run_state(
        gone
    )
    elsewhere = summary_of(tmp_path / "c", "another-node", 1234, now_iso(-10))
    assert store.run_state(elsewhere).startswith("running (pid 1234 on another-node")
    silent = summary_of(tmp_path / "d", "another-node", 1234, now_iso(-store.STALE - 60))
    assert "no update for more than" in store.run_state(silent)
    (tmp_path / "e").mkdir()
    (tmp_path / "e" / "summary.json").write_text(json.dumps({"status": "finished"}))
    assert store.run_state(tmp_path / "e") is None and store.run_state(tmp_path / "f") is None


def test_the_report_names_a_dead_run_of_a_pending_point(tmp_path):
    out = tmp_path / "sweep"
    run_sweep("--grid", "s=5,10", "--set", *TINY, "--out", out, "--quiet", check=0)
    (row, other) = read_csv(out / "results.csv")
    pdir = out / "points" / row["dir"]
    (pdir / "done.json").unlink()  # as if the sweep had been killed while the point ran
    summary_of(pdir, socket.gethostname(), a_dead_pid(), now_iso(-30))
    proc = run_sweep("--grid", "s=5,10", "--set", *TINY, "--out", out, "--collect", check=1)
    assert f"{row['dir']}: dead (pid" in proc.stdout and "the process is gone" in proc.stdout


def test_a_relative_out_is_the_callers_directory(tmp_path):
    """Run from outside the repository, a relative --out lands where the caller is."""
    elsewhere = tmp_path / "caller"
    elsewhere.mkdir()
    before = set((REPO / "runs").glob("*")) if (REPO / "runs").exists() else set()
    env = {**os.environ, "PYTHONPATH": str(REPO), "SAWTOOTH_BUILD": str(engines.build_dir())}
    proc = subprocess.run(
        sweep_cmd("--grid", "s=5", "--set", *TINY, "--out", "runs/rel", "--quiet"),
        cwd=elsewhere,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (elsewhere / "runs" / "rel" / "results.csv").exists()
    after = set((REPO / "runs").glob("*")) if (REPO / "runs").exists() else set()
    assert after == before
