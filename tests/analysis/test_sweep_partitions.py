"""The multi-partition path (inputs/in.partitions, uloop): a sweep run locally with
`mpirun -np 2 ... -partition 2x1` and the printed cluster command both give every point a
summary.json identical, byte for byte, to the normal path's (serial points, same seed; one
partition runs two points, the second after `clear`); failures and timeouts are recorded."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from analysis import engines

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
        # the same results; only the identity of the run (its run id) differs
        sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
        assert sa.pop("run_id") != sb.pop("run_id") and sa == sb, name
        assert (a / "strata.dat").read_bytes() == (b / "strata.dat").read_bytes(), name
    assert without(read_csv(out / "results.csv"), "wall_time") == \
        without(read_csv(normal / "results.csv"), "wall_time")
    assert (out / "profiles.csv").read_text() == (normal / "profiles.csv").read_text()


def test_two_partitions_locally(tmp_path, normal):
    out = tmp_path / "sweep"
    proc = run_sweep(*GRID, "--set", *TINY, "--partitions", "2", "--out", out, "--quiet", check=0)
    assert "4 ok, 0 failed, 0 pending" in proc.stdout
    job = out / "partitions" / "job1"
    assert sorted(p.name for p in (job / "logs").iterdir()) == \
        ["log.0", "log.1", "log.lammps", "screen.0", "screen.1"]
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
    proc = run_sweep(*GRID, "--set", *TINY, "--partitions", "2", "--print-cluster-command",
                     "--out", out, check=0)
    lines = [l for l in proc.stdout.splitlines() if not l.startswith("#")]
    assert lines[0].startswith("cd ") and "rm -f tmp.lammps.variable" in lines[0]
    assert re.search(r"-np 2 .*-partition 2x1 -in \S+/inputs/in.partitions", lines[1])
    assert "--collect" in proc.stdout
    job = out / "cluster" / "job1"
    assert sorted(p.name for p in (job / "tasks").iterdir()) == \
        ["reset.lmp", "task1.lmp", "task2.lmp", "task3.lmp", "task4.lmp"]
    for d in point_dirs(out):     # prepared, not run
        assert (d / "point.json").exists() and (d / "point.lmp").exists()
        assert not (d / "summary.json").exists()
    assert "4 pending" in run_sweep(*GRID, "--set", *TINY, "--out", out, "--collect",
                                    check=1).stdout

    # what a user would submit: the printed command, as a shell script
    job_run = subprocess.run(["sh", str(job / "job.sh")], capture_output=True, text=True,
                             env=engines.mpi_env(), timeout=300)
    assert job_run.returncode == 0, job_run.stdout + job_run.stderr

    collected = run_sweep(*GRID, "--set", *TINY, "--out", out, "--collect", check=0)
    assert "4 ok, 0 failed, 0 pending" in collected.stdout
    assert_same_as_normal(out, normal)


def test_failure_and_timeout_in_partitions(tmp_path):
    out = tmp_path / "sweep"
    set_ = [t for t in TINY if not t.startswith("cycles=")] + ["h=2"]
    proc = run_sweep("--grid", "dt=0.005,0.5", "cycles=4,3000", "--set", *set_,
                     "--partitions", "2", "--timeout", "6", "--out", out, "--quiet", check=1)
    rows = {(r["dt"], r["cycles"]): r for r in read_csv(out / "results.csv")}
    assert rows["0.005", "4"]["status"] == "ok"
    timed_out = rows["0.005", "3000"]
    assert timed_out["status"] == "failed" and "timeout" in timed_out["error"]
    assert (out / "points" / timed_out["dir"] / "lammps.incomplete").exists()
    for key in (("0.5", "4"), ("0.5", "3000")):
        r = rows[key]
        assert r["status"] == "failed" and "LAMMPS error" in r["error"]
        rec = json.loads((out / "points" / r["dir"] / "failed.json").read_text())
        assert any(l.startswith("ERROR") and "Pair gran/lj" in l for l in rec["log_tail"])
    assert "1 ok, 3 failed, 0 pending" in proc.stdout
