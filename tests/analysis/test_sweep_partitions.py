# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The multi-partition path (inputs/in.partitions, uloop): a sweep run locally with
`mpirun -np 2 ... -partition 2x1` and the printed cluster command both give every point a
summary.json identical, byte for byte, to the normal path's (serial points, same seed; one
partition runs two points, the second after `clear`), cells of spheres (dimension 3) beside 2D
points too; failures and timeouts are recorded."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from analysis import engines, results

sys.path.insert(0, str(Path(__file__).resolve().parent))  # helpers, any import mode
from test_sweep import TINY, point_dirs, read_csv, run_sweep, without  # noqa: E402

# h changes the derived variables too (nlevels auto -> an equal-style variable): what one point
# leaves behind must not leak into the next one a partition runs after `clear`
GRID = ["--grid", "s=5,20", "h=2,3"]
TINY = [t for t in TINY if not t.startswith("h=")]


@pytest.fixture(scope="module")
def normal(tmp_path_factory):
    out = tmp_path_factory.mktemp("normal") / "sweep"
    run_sweep(*GRID, "--set", *TINY, "--workers", "2", "--out", out, "--quiet", check=0)
    return out


def assert_same_as_normal(out, normal):
    names = [d.name for d in point_dirs(normal)]
    assert [d.name for d in point_dirs(out)] == names and len(names) == 4
    for name in names:
        a, b = out / "points" / name, normal / "points" / name
        # the same results; only the identity of the run and its speed differ
        sa, sb = (results.Summary.load(d) for d in (a, b))
        assert sa.run_id != sb.run_id and sa.physics() == sb.physics(), name
        assert (a / "strata.dat").read_bytes() == (b / "strata.dat").read_bytes(), name
    assert without(read_csv(out / "results.csv"), "wall_time") == without(
        read_csv(normal / "results.csv"), "wall_time"
    )
    assert (out / "profiles.csv").read_text() == (normal / "profiles.csv").read_text()


def test_two_partitions_locally(tmp_path, normal):
    out = tmp_path / "sweep"
    proc = run_sweep(*GRID, "--set", *TINY, "--partitions", "2", "--out", out, "--quiet", check=0)
    assert "4 ok, 0 failed, 0 pending" in proc.stdout
    job = out / "partitions" / "job1"
    assert sorted(p.name for p in (job / "logs").iterdir()) == [
        "log.0",
        "log.1",
        "log.lammps",
        "screen.0",
        "screen.1",
    ]
    assert "Running on 2 partitions" in (job / "logs" / "log.lammps").read_text()
    # points 3 and 4 went to whichever partition asked first, after a point and a clear (the
    # universe screen: mpirun's stdout)
    screen = (job / "output.txt").read_text()
    for value in (3, 4):
        assert re.search(rf"Increment via next: value {value} on partition [01]\n", screen)
    for d in point_dirs(out):
        assert (d / "lammps.done").exists() and (d / "done.json").exists()
        assert "sweep point" in (d / "log.lammps").read_text()
    assert_same_as_normal(out, normal)


def test_printed_cluster_command(tmp_path, normal):
    out = tmp_path / "sweep"
    proc = run_sweep(
        *GRID, "--set", *TINY, "--partitions", "2", "--print-cluster-command", "--out", out, check=0
    )
    lines = [l for l in proc.stdout.splitlines() if not l.startswith("#")]
    assert lines[0].startswith("cd ") and "rm -f tmp.lammps.variable" in lines[0]
    assert re.search(r"-np 2 .*-partition 2x1 -in \S+/inputs/in.partitions", lines[1])
    assert "--collect" in proc.stdout
    job = out / "cluster" / "job1"
    assert sorted(p.name for p in (job / "tasks").iterdir()) == [
        "reset.lmp",
        "task1.lmp",
        "task2.lmp",
        "task3.lmp",
        "task4.lmp",
    ]
    for d in point_dirs(out):  # prepared, not run
        assert (d / "point.json").exists() and (d / "point.lmp").exists()
        assert not (d / "summary.json").exists()
    assert (
        "4 pending" in run_sweep(*GRID, "--set", *TINY, "--out", out, "--collect", check=1).stdout
    )

    # what a user would submit: the printed command, as a shell script
    job_run = subprocess.run(
        ["sh", str(job / "job.sh")],
        capture_output=True,
        text=True,
        env=engines.mpi_env(),
        timeout=300,
    )
    assert job_run.returncode == 0, job_run.stdout + job_run.stderr

    collected = run_sweep(*GRID, "--set", *TINY, "--out", out, "--collect", check=0)
    assert "4 ok, 0 failed, 0 pending" in collected.stdout
    assert_same_as_normal(out, normal)


def test_failure_and_timeout_in_partitions(tmp_path):
    out = tmp_path / "sweep"
    # at f = 0.5, not TINY's 1.0: a layer shaken that hard throws a grain out of the box now and
    # then (lost_grains), which would end the long point before its timeout
    set_ = [("f=0.5" if t == "f=1.0" else t) for t in TINY if not t.startswith("cycles=")]
    set_ += ["h=2"]
    proc = run_sweep(
        "--grid",
        "dt=0.005,0.5",
        "cycles=4,300000",
        "--set",
        *set_,
        "--partitions",
        "2",
        "--timeout",
        "6",
        "--out",
        out,
        "--quiet",
        check=1,
    )
    rows = {(r["dt"], r["cycles"]): r for r in read_csv(out / "results.csv")}
    assert rows["0.005", "4"]["status"] == "ok"
    timed_out = rows["0.005", "300000"]
    assert timed_out["status"] == "failed" and "timeout" in timed_out["error"]
    assert (out / "points" / timed_out["dir"] / "lammps.incomplete").exists()
    for key in (("0.5", "4"), ("0.5", "300000")):
        r = rows[key]
        assert r["status"] == "failed" and "LAMMPS error" in r["error"]
        rec = json.loads((out / "points" / r["dir"] / "failed.json").read_text())
        assert any(l.startswith("ERROR") and "Pair gran/lj" in l for l in rec["log_tail"])
    assert "1 ok, 3 failed, 0 pending" in proc.stdout


@pytest.mark.parametrize("engine", ["launcher", "plugin"])
def test_error_ends_the_job_and_only_lost_points_run_again(tmp_path, engine):
    """LAMMPS cannot survive an ERROR in one partition (it aborts the whole MPI job, README:
    Cluster), neither Debian's library nor the PLUGIN host built with C++ exceptions: the point
    in flight on the other partition is lost and runs again in a new job, alone; the point
    finished before the abort keeps its marker, the failed one is recorded with its ERROR. The
    exceptions build aborts before the failing point's log gets its ERROR line: then each point
    in flight runs alone, which tells the failing one."""
    if engines.get(engine).missing():
        pytest.skip(engines.get(engine).missing())
    out = tmp_path / "sweep"
    set_ = [t for t in TINY if not t.startswith("cycles=")] + ["h=2", "cycles=200"]
    # longest first: dt = 0.0002 (25 times the steps of dt = 0.005: in flight at the abort on a
    # busy machine too) on one partition; on the other dt = 0.005, then dt = 0.5, which stops at
    # its first impact while the long one runs
    proc = run_sweep(
        "--grid",
        "dt=0.005,0.5,0.0002",
        "--set",
        *set_,
        "--partitions",
        "2",
        "--engine",
        engine,
        "--out",
        out,
        "--quiet",
        check=1,
    )
    assert "2 ok, 1 failed, 0 pending" in proc.stdout
    rows = {r["dt"]: r for r in read_csv(out / "results.csv")}
    assert [rows[dt]["status"] for dt in ("0.0002", "0.005", "0.5")] == ["ok", "ok", "failed"]
    jobs = out / "partitions"
    # the whole job ended: Open MPI reports the abort as MPI_ABORT or, when it catches the other
    # partition mid-message, as an ORTE error
    job1 = (jobs / "job1" / "output.txt").read_text()
    assert "MPI_ABORT" in job1 or "ORTE_ERROR_LOG" in job1, job1[-2000:]

    def points_of(job):
        tasks = sorted(p.name for p in (jobs / job / "tasks").iterdir() if p.name != "reset.lmp")
        return [
            dt
            for t in tasks
            for dt in rows
            if rows[dt]["dir"] in (jobs / job / "tasks" / t).read_text()
        ]

    assert points_of("job1") == ["0.0002", "0.005", "0.5"]
    assert points_of("job2") == ["0.0002"], "only the lost point runs again"
    blamed_in = "job1" if engine == "launcher" else "job3"
    assert sorted(p.name for p in jobs.iterdir()) == sorted({"job1", "job2", blamed_in})
    if engine == "plugin":
        assert points_of("job3") == ["0.5"]
    made_by = {
        dt: json.loads((out / "points" / rows[dt]["dir"] / "point.json").read_text())["command"]
        for dt in rows
    }
    assert made_by["0.0002"].startswith("multi-partition job job2")
    assert made_by["0.005"].startswith("multi-partition job job1")
    rec = json.loads((out / "points" / rows["0.5"]["dir"] / "failed.json").read_text())
    assert f"LAMMPS error in multi-partition job {blamed_in}" in rec["reason"]
    assert "ERROR" in rec["error"] and "Pair gran/lj" in rec["error"]


def test_cell_points_in_partitions(tmp_path):
    """The cell's points (dimension 3, two gaps) run in the partitions as 2D points do, beside
    2D points of the same grid (a partition runs a 2D point and a cell after one another, the
    variables of one reset before the other): every summary as the normal path's, the cell's
    saying dimension 3."""
    grid = ["--grid", "dimension=3,2", "gap=1.5,2.5"]
    tiny = [*TINY, "h=2"]
    normal = tmp_path / "normal"
    run_sweep(*grid, "--set", *tiny, "--workers", "2", "--out", normal, "--quiet", check=0)
    out = tmp_path / "sweep"
    proc = run_sweep(*grid, "--set", *tiny, "--partitions", "2", "--out", out, "--quiet", check=0)
    assert "4 ok, 0 failed, 0 pending" in proc.stdout
    assert_same_as_normal(out, normal)
    for d in point_dirs(out):
        s = results.Summary.load(d).data
        if s["parameters"]["dimension"] == 3:
            assert s["dimension"] == "3" and s["cell"]["gap"] == s["parameters"]["gap"], d.name
            assert s["grains"] == 20 * 2 * int(s["parameters"]["gap"]), d.name
        else:
            assert "cell" not in s and s["grains"] == 20 * 2, d.name
