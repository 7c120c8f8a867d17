# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A stiff point that stops with [step_limit] runs again at half its dt when the user allows it
(--retry-step-limit), at most core.RETRIES times, and results.csv says so (dt_used, retry); it is
never retried silently, without the flag, or after another ending. A sweep without --timeout
stops a point at the cost model's timeout.

The stiff scene: 40 grains at f = 1 with step_limit lowered to 0.08; the first impact moves a
grain-base pair by 0.10 sigma_ij in one step at dt = 0.005, by 0.05 at dt = 0.0025 (both
engines), so the point stops at the protocol's dt and finishes at half of it. With step_limit
0.02 it stops at dt / 4 too: it is given up after two retries."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from analysis import cost, engines, parameters
from analysis.sweep import core, local, slurm

sys.path.insert(0, str(Path(__file__).resolve().parent))  # helpers, any import mode
from test_sweep import REPO, read_csv, run_sweep  # noqa: E402

STIFF = ["f=1.0", "width=20", "h=2", "cycles=4", "equilibrate=2", "blocks=2"]


def needs(engine):
    if engines.get(engine).missing():
        pytest.skip(engines.get(engine).missing())


def stiff_sweep(out, engine, step_limit, *flags, check=None):
    return run_sweep(
        "--grid",
        f"step_limit={step_limit}",
        "--set",
        *STIFF,
        "--engine",
        engine,
        "--out",
        out,
        *flags,
        check=check,
    )


@pytest.mark.parametrize("engine", ["reference", "launcher"])
def test_a_stiff_point_runs_again_at_half_the_step(tmp_path, engine):
    needs(engine)
    out = tmp_path / "sweep"
    proc = stiff_sweep(out, engine, "0.08", "--retry-step-limit", check=0)
    assert "runs again at dt = 0.0025" in proc.stderr
    (row,) = read_csv(out / "results.csv")
    assert row["status"] == "ok"
    assert float(row["dt_used"]) == parameters.dt_used(1.0, 0.0025) == 0.0025
    assert row["retry"] == "stopped [step_limit] at dt = 0.005; run again at dt = 0.0025"
    # never silently: the report names it too
    assert "run again at a smaller dt" in proc.stdout and row["retry"] in proc.stdout
    done = (out / "points" / row["dir"] / "done.json").read_text()
    assert '"run_params": {\n  "dt": "0.0025"' in done and '"kind": "step_limit"' in done


def test_without_the_flag_a_stiff_point_fails_and_a_rerun_with_it_retries(tmp_path):
    needs("reference")
    out = tmp_path / "sweep"
    stiff_sweep(out, "reference", "0.08", check=1)
    (row,) = read_csv(out / "results.csv")
    assert row["status"] == "failed" and "[step_limit]" in row["error"]
    assert row["retry"] == "" and row["dt_used"] == ""
    stiff_sweep(out, "reference", "0.08", check=1)  # a plain rerun keeps the failure
    assert read_csv(out / "results.csv")[0]["status"] == "failed"
    stiff_sweep(out, "reference", "0.08", "--retry-step-limit", check=0)
    (row,) = read_csv(out / "results.csv")
    assert row["status"] == "ok" and float(row["dt_used"]) == 0.0025


def test_a_point_is_given_up_after_the_last_retry(tmp_path):
    needs("reference")
    out = tmp_path / "sweep"
    stiff_sweep(out, "reference", "0.02", "--retry-step-limit", check=1)
    (row,) = read_csv(out / "results.csv")
    assert core.RETRIES == 2
    assert row["status"] == "failed" and "[step_limit]" in row["error"]
    assert row["retry"] == "stopped [step_limit] at dt = 0.005, 0.0025; run again at dt = 0.00125"
    # and a rerun with the flag does not try it again
    proc = stiff_sweep(out, "reference", "0.02", "--retry-step-limit", check=1)
    assert "runs again" not in proc.stderr


def test_other_endings_are_never_retried(tmp_path):
    needs("reference")
    out = tmp_path / "sweep"
    proc = run_sweep(
        "--grid",
        "overlap_limit=0.95",
        "--set",
        *STIFF,
        "--engine",
        "reference",
        "--retry-step-limit",
        "--out",
        out,
        check=1,
    )
    (row,) = read_csv(out / "results.csv")
    assert row["status"] == "failed" and "[overlap_limit]" in row["error"]
    assert row["retry"] == "" and "runs again" not in proc.stderr
    assert not list(out.glob("points/*/point.json"))[0].read_text().count("run_params")


def test_the_retry_needs_a_step_the_engines_take(tmp_path):
    """Half the step must still keep cycles x steps per cycle below LAMMPS's run limit."""
    needs("reference")
    sweep = core.build_sweep(tmp_path / "s", engines.get("reference"), [], [("cycles", "1000")])
    (p,) = sweep.points
    stopped = {"status": "failed", "ending": {"kind": "step_limit", "message": ""}}
    assert sweep.retry_params(p, stopped) == {"dt": "0.0025"}
    assert sweep.retry_params(p, {**stopped, "ending": {"kind": "overlap_limit"}}) is None
    assert sweep.retry_params(p, {**stopped, "retries": [{}, {}]}) is None
    huge = core.build_sweep(
        tmp_path / "t", engines.get("reference"), [], [("cycles", "5000000"), ("equilibrate", "0")]
    )
    assert huge.retry_params(huge.points[0], stopped) is None  # 5e6 x 800 > 2^31 - 1


def test_a_sweep_without_timeout_stops_a_point_at_the_cost_models(tmp_path, monkeypatch):
    """No --timeout: each point gets cost.timeout of its estimate (here made tiny, so that the
    point, which takes longer to start, is stopped), recorded as a timeout."""
    needs("launcher")
    fixed = [tuple(kv.split("=")) for kv in STIFF]
    sweep = core.build_sweep(tmp_path / "sweep", engines.get("launcher"), [("s", "10")], fixed)
    estimate = sweep.estimate(sweep.points[0])
    assert sweep.timeouts(sweep.points) == {0: cost.SLACK * estimate + cost.MARGIN}
    assert sweep.timeouts(sweep.points, given=7.0) == {0: 7.0}
    monkeypatch.setattr(cost, "timeout", lambda estimate: 0.05)
    with core.opened(sweep) as (table, pending):
        status = local.run(sweep, table, pending, quiet=True)
    assert status is None
    rec = table.records[0]
    assert rec["status"] == "failed" and rec["reason"] == "timeout after 0.05 s"
    assert rec["ending"]["kind"] == "timeout"


def test_an_array_task_retries_as_the_local_path_does(tmp_path):
    """--slurm --retry-step-limit: the job records the flag and its srun words, gives each point
    time for its retries (7 first runs' worth), and its task runs the stiff point again."""
    needs("reference")
    out = tmp_path / "sweep"
    stiff_sweep(
        out, "reference", "0.08", "--retry-step-limit", "--slurm", "--timeout", "100", check=0
    )
    job = out / "slurm" / "job1"
    meta = json.loads((job / "batches.json").read_text())
    assert meta["retry_step_limit"] is True and meta["srun"][0] == "srun"
    assert slurm.runs_factor(True) == 7 and slurm.runs_factor(False) == 1
    assert "#SBATCH --time=0-00:17:00\n" in (job / "job.sh").read_text()  # 7 x 100 s + 300 s
    task = subprocess.run(
        [sys.executable, "-m", "analysis.sweep.slurm", "run", str(job), "0"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert task.returncode == 0, task.stdout + task.stderr
    stiff_sweep(out, "reference", "0.08", "--retry-step-limit", "--collect", check=0)
    (row,) = read_csv(out / "results.csv")
    assert row["status"] == "ok" and float(row["dt_used"]) == 0.0025 and row["retry"]
