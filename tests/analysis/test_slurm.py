# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The sweep's Slurm path against a real one-node Slurm (Debian's slurmctld, slurmd and munged,
started by tools/slurm-local.sh in a temporary directory and stopped afterwards): an array sweep
with one point failing on purpose (dt = 0.5: accepted by the option checks, then the kernel stops
loudly on its step_limit check) finishes the five others with tables identical to the local
path's and records the failure with its output tail; --resubmit runs only that point; a task
cancelled (scancel) mid-run loses nothing, and its resubmission duplicates nothing; one LAMMPS
point on 2 ranks through srun gives the local path's summary.json; a target-error point runs its
replicas as separate array tasks, stopped through their control files; a sweep of the 3D cell on
either engine ends with every point ok, as on the local path, its summaries saying dimension 3. If
the daemons cannot start here the tests are skipped with the reason, never passed."""

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from analysis import engines, replicas, results

sys.path.insert(0, str(Path(__file__).resolve().parent))  # helpers, any import mode
from test_sweep import TINY, read_csv, run_sweep, without  # noqa: E402

SCRIPT = engines.REPO / "tools" / "slurm-local.sh"
WAIT = 900  # seconds a job may take on a loaded machine before the test gives up
KERNEL = ["--engine", "reference"]
# six points, the last one unstable; dt sets the cost, so the order of the runs is not the grid's
GRID = [
    "--grid",
    "dt=0.002,0.0025,0.003,0.004,0.005,0.5",
    "--set",
    "s=10",
    *[t for t in TINY if not t.startswith("dt=")],
]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A running one-node Slurm; SLURM_CONF points the clients at it for the module's tests."""
    missing = [exe for exe in ("slurmctld", "slurmd", "munged", "sbatch") if not shutil.which(exe)]
    if missing:
        pytest.skip(
            f"Slurm is not installed ({', '.join(missing)} not found): apt-get install "
            "slurm-wlm munge (tools/setup.sh does)"
        )
    if not Path(engines.paths().get("reference") or "").is_file():
        pytest.skip("the reference kernel is not built")
    d = tmp_path_factory.mktemp("slurm")
    start = subprocess.run(
        ["bash", str(SCRIPT), "start", str(d)],
        capture_output=True,
        text=True,
        timeout=180,
        stdin=subprocess.DEVNULL,
    )
    if start.returncode != 0:
        pytest.skip(
            f"the one-node Slurm did not start here (tools/slurm-local.sh exit "
            f"{start.returncode}): {start.stderr.strip()[-1500:]}"
        )
    old = os.environ.get("SLURM_CONF")
    os.environ["SLURM_CONF"] = str(d / "slurm.conf")
    try:
        yield d
    finally:
        # running jobs survive slurmd: cancel them and let them end before the daemons stop
        subprocess.run(["scancel", "--user", str(os.getuid())], capture_output=True, timeout=60)
        for _ in range(60):
            q = subprocess.run(["squeue", "-h"], capture_output=True, text=True, timeout=60)
            if q.returncode != 0 or not q.stdout.strip():
                break
            time.sleep(1)
        subprocess.run(["bash", str(SCRIPT), "stop", str(d)], capture_output=True, timeout=120)
        shutil.rmtree(d, ignore_errors=True)
        if old is None:
            os.environ.pop("SLURM_CONF", None)
        else:
            os.environ["SLURM_CONF"] = old


def job_id(out, n):
    return (out / "slurm" / f"job{n}" / "job_id").read_text().strip()


def batches(out, n):
    return json.loads((out / "slurm" / f"job{n}" / "batches.json").read_text())["batches"]


def squeue(jid):
    q = subprocess.run(
        ["squeue", "-h", "-r", "-j", jid, "-o", "%K %T"], capture_output=True, text=True, timeout=60
    )
    return q.stdout.split("\n") if q.returncode == 0 and q.stdout.strip() else []


def wait_gone(jid, timeout=WAIT):
    """Waits until no task of job jid is queued or running any more."""
    t0 = time.time()
    while squeue(jid):
        assert time.time() - t0 < timeout, f"job {jid} still queued after {timeout} s"
        time.sleep(1)


def task_states(jid):
    """{array task: JobState} from scontrol (this cluster has no accounting database)."""
    show = subprocess.run(
        ["scontrol", "show", "job", "-o", jid], capture_output=True, text=True, timeout=60
    )
    states = {}
    for line in show.stdout.splitlines():
        f = dict(w.split("=", 1) for w in line.split() if "=" in w)
        if f.get("ArrayTaskId", "").isdigit():
            states[int(f["ArrayTaskId"])] = f["JobState"]
    return states


def markers(out):
    """{point directory: (marker name, mtime_ns)} of every finished point."""
    found = {}
    for d in (out / "points").iterdir():
        for name in ("done.json", "failed.json"):
            if (d / name).exists():
                assert d.name not in found, f"{d.name}: two markers"
                found[d.name] = (name, (d / name).stat().st_mtime_ns)
    return found


def summary(path):
    """summary.json without what depends on where and how fast it ran, and the run's own id."""
    return results.Summary.load(path).physics()


def assert_same_tables(out, local):
    """Results and profiles as the local path's (the wall times aside), the same summaries and
    per-level data files."""
    assert without(read_csv(out / "results.csv"), "wall_time") == without(
        read_csv(local / "results.csv"), "wall_time"
    )
    assert (out / "profiles.csv").read_text() == (local / "profiles.csv").read_text()
    for d in (local / "points").iterdir():
        if (d / "summary.json").exists():
            assert summary(out / "points" / d.name / "summary.json") == summary(
                d / "summary.json"
            ), d.name
            assert (out / "points" / d.name / "strata.dat").read_bytes() == (
                d / "strata.dat"
            ).read_bytes(), d.name


def test_array_sweep_isolates_a_failure_and_resubmits_it(cluster, tmp_path):
    local = tmp_path / "local"
    run_sweep(*KERNEL, *GRID, "--workers", "2", "--out", local, "--quiet", check=1)
    out = tmp_path / "slurm"
    # three tasks of two points each (each point is estimated at about 0.5 s), two at a time;
    # the options a site needs pass through to the job script and this cluster accepts them
    written = run_sweep(
        *KERNEL,
        *GRID,
        "--out",
        out,
        "--slurm",
        "--task-work",
        "1.2",
        "--max-running",
        "2",
        "--partition",
        "local",
        "--account",
        "physics",
        "--sbatch=--mem=200M",
        "--setup",
        "echo set-up line ran",
        check=0,
    )
    script = (out / "slurm" / "job1" / "job.sh").read_text()
    for line in (
        "#SBATCH --array=0-2%2",
        "#SBATCH --partition=local",
        "#SBATCH --account=physics",
        "#SBATCH --mem=200M",
        "#SBATCH --ntasks=1",
        "echo set-up line ran",
    ):
        assert line + "\n" in script, line
    assert "#SBATCH --time=0-00:08:00\n" in script  # 2 x (3 x 0.5 s + 60 s) + 300 s, rounded up
    assert not (out / "slurm" / "job1" / "job_id").exists(), "written, not submitted"
    assert "sbatch --parsable" in written.stdout
    tasks = batches(out, 1)
    assert sorted(len(b) for b in tasks) == [2, 2, 2]
    # every batch runs its longest point first (dt sets the cost here: the smaller, the longer)
    assert all(float(b[0]["estimate"]) >= float(b[1]["estimate"]) for b in tasks)

    # submitted by hand as the tool suggests
    subprocess.run(
        written.stdout.split("by hand: ", 1)[1].splitlines()[0], shell=True, check=True, timeout=60
    )
    jid = job_id(out, 1)
    wait_gone(jid)
    bad = next(e for b in tasks for e in b if "_dt0.5" in e["dir"])
    bad_task = next(k for k, b in enumerate(tasks) if bad in b)
    assert task_states(jid) == {k: "FAILED" if k == bad_task else "COMPLETED" for k in range(3)}

    status = run_sweep(*KERNEL, *GRID, "--out", out, "--status", check=1)
    assert "5 done, 1 failed, 0 running, 0 pending, 0 missing" in status.stdout
    assert f"failed: {bad['dir']}" in status.stdout
    collected = run_sweep(*KERNEL, *GRID, "--out", out, "--collect", check=1)
    assert "5 ok, 1 failed, 0 pending" in collected.stdout
    assert_same_tables(out, local)
    rec = json.loads((out / "points" / bad["dir"] / "failed.json").read_text())
    assert rec["reason"] == "exit status 3" and "[step_limit]" in rec["error"]
    assert any("UNSTABLE" in line for line in rec["output_tail"])
    assert rec["slurm_job"] == f"{jid}_{bad_task}"
    mate = next(e for e in tasks[bad_task] if e is not bad)
    assert (out / "points" / mate["dir"] / "done.json").exists(), "its batch-mate finished"
    log = (out / "slurm" / "job1" / "logs" / f"task-{bad_task}.out").read_text()
    assert "set-up line ran" in log and f"failed: {bad['dir']}" in log

    before = markers(out)
    proc = run_sweep(*KERNEL, *GRID, "--out", out, "--resubmit", check=0)
    assert "submitted: job" in proc.stdout
    assert [[e["dir"] for e in b] for b in batches(out, 2)] == [[bad["dir"]]]
    jid2 = job_id(out, 2)
    wait_gone(jid2)
    after = markers(out)
    assert {k: v for k, v in after.items() if k != bad["dir"]} == {
        k: v for k, v in before.items() if k != bad["dir"]
    }, "only the failed point ran again"
    assert after[bad["dir"]][1] != before[bad["dir"]][1]
    rec = json.loads((out / "points" / bad["dir"] / "failed.json").read_text())
    assert rec["slurm_job"] == f"{jid2}_0"
    status = run_sweep(*KERNEL, *GRID, "--out", out, "--status", check=1)
    assert "5 done, 1 failed" in status.stdout
    assert_same_tables(out, local)


def test_cancelled_task_loses_and_duplicates_nothing(cluster, tmp_path):
    # four points of a few seconds each in one task, run one after the other (long enough for
    # the checks below to see the task still running, on a fast machine too)
    grid = [
        "--grid",
        "s=5,10,20,40",
        "--set",
        "f=1.0",
        "h=4",
        "width=90",
        "cycles=4000",
        "equilibrate=100",
        "blocks=2",
    ]
    out = tmp_path / "slurm"
    run_sweep(*KERNEL, *grid, "--out", out, "--slurm", "--submit", "--task-work", "1e6", check=0)
    assert len(batches(out, 1)) == 1
    jid = job_id(out, 1)
    t0 = time.time()
    while not (
        markers(out) and len(list((out / "points").glob("*/point.json"))) > len(markers(out))
    ):
        assert squeue(jid), "the task ended before it could be cancelled mid-run"
        assert time.time() - t0 < WAIT
        time.sleep(0.2)
    running = run_sweep(*KERNEL, *grid, "--out", out, "--status", check=3)
    # one engine at a time (the point before it may still be writing its record: running too)
    assert running.stdout.count(": running (pid ") == 1, running.stdout
    # a local run would wipe the point the task is running: refused
    refused = run_sweep(*KERNEL, *grid, "--out", out, check=2)
    assert f"Slurm job(s) {jid} of this sweep are still queued or running" in refused.stderr
    subprocess.run(["scancel", jid], check=True, timeout=60)
    wait_gone(jid)
    assert task_states(jid) == {0: "CANCELLED"}
    kept = markers(out)
    assert kept and all(
        name == "done.json" for name, _ in kept.values()
    ), "the cancelled point is not recorded as failed"
    status = run_sweep(*KERNEL, *grid, "--out", out, "--status", check=1)
    assert (
        f"{len(kept)} done, 0 failed, 0 running, 0 pending, {4 - len(kept)} missing"
        in status.stdout
    )

    run_sweep(*KERNEL, *grid, "--out", out, "--resubmit", check=0)
    assert sorted(e["dir"] for e in batches(out, 2)[0]) == sorted(
        e["dir"] for e in batches(out, 1)[0] if e["dir"] not in kept
    )
    wait_gone(job_id(out, 2))
    final = markers(out)
    assert len(final) == 4 and all(name == "done.json" for name, _ in final.values())
    assert {k: final[k] for k in kept} == kept, "finished points were not run again"
    assert (
        "4 ok, 0 failed, 0 pending"
        in run_sweep(*KERNEL, *grid, "--out", out, "--collect", check=0).stdout
    )
    local = tmp_path / "local"
    run_sweep(*KERNEL, *grid, "--workers", "2", "--out", local, "--quiet", check=0)
    assert_same_tables(out, local)


def test_lammps_point_on_two_ranks_through_srun(cluster, tmp_path):
    args = ["--grid", "s=5", "--set", *TINY, "--np", "2"]
    local = tmp_path / "local"
    run_sweep(*args, "--out", local, "--quiet", check=0)
    out = tmp_path / "slurm"
    run_sweep(*args, "--out", out, "--slurm", "--submit", check=0)
    assert "#SBATCH --ntasks=2\n" in (out / "slurm" / "job1" / "job.sh").read_text()
    assert batches(out, 1)[0][0]["command"][:2] == ["srun", "--ntasks=2"]
    wait_gone(job_id(out, 1))
    assert "1 done" in run_sweep(*args, "--out", out, "--status", check=0).stdout
    run_sweep(*args, "--out", out, "--collect", check=0)
    assert_same_tables(out, local)


def test_a_target_points_replicas_run_as_separate_array_tasks(cluster, tmp_path):
    # one point to a target error: its 4 first replicas are 4 array tasks (2 run at once on this
    # node); the rule each task applies to all of them on disk stops them through their control
    # files, and a task whose siblings wait for the node ends its replica where the rule judges
    # (it would run to its cap unjudged) and runs the missing ones itself
    args = [*KERNEL, "--set", "s=10", *TINY, "--target-error", "0.05", "--max-cycles", "50000"]
    out = tmp_path / "slurm"
    run_sweep(*args, "--out", out, "--slurm", "--submit", check=0)
    tasks = batches(out, 1)
    assert [[e["replica"] for e in b] for b in tasks] == [[0], [1], [2], [3]]
    jid = job_id(out, 1)
    wait_gone(jid)
    assert task_states(jid) == {k: "COMPLETED" for k in range(4)}
    assert "1 done" in run_sweep(*args, "--out", out, "--status", check=0).stdout
    run_sweep(*args, "--out", out, "--collect", check=0)
    (r,) = read_csv(out / "results.csv")
    assert r["stopped_by"] == "target" and float(r["err"]) <= 0.05 and r["flag"] == ""
    assert r["error_from"] == "replicas" and int(r["replicas"]) >= 4
    pdir = out / "points" / r["dir"]
    judged = json.loads((pdir / "decision.json").read_text())["lengths"]
    assert len(judged) == int(r["replicas"]) and min(judged.values()) >= 2 + 200  # the minimum
    owners = {c["owner"] for c in replicas.claims(pdir).values()}
    assert owners <= {f"{jid}_{k}" for k in range(4)} and len(owners) >= 2
    for k in range(int(r["replicas"])):
        s = results.Summary.load(replicas.replica_dir(pdir, k))
        # stopped by the rule, before its cap (how far past the rule's look depends on the load)
        assert s.ended_by == "control" and s.cycles_done < 3000, k


@pytest.mark.parametrize("engine", ["launcher", "reference"])
def test_a_cell_sweep_through_slurm(cluster, tmp_path, engine):
    """The quasi-2D cell (dimension 3, walls two gaps apart) as an array sweep on either engine:
    every point ok, its summary that of the local path and saying dimension 3 with its gap."""
    args = ["--engine", engine, "--grid", "gap=1.5,2", "--set", "dimension=3", *TINY]
    local = tmp_path / "local"
    run_sweep(*args, "--workers", "2", "--out", local, "--quiet", check=0)
    out = tmp_path / "slurm"
    run_sweep(*args, "--out", out, "--slurm", "--submit", check=0)
    jid = job_id(out, 1)
    wait_gone(jid)
    assert set(task_states(jid).values()) == {"COMPLETED"}
    assert "2 done, 0 failed" in run_sweep(*args, "--out", out, "--status", check=0).stdout
    assert (
        "2 ok, 0 failed, 0 pending" in run_sweep(*args, "--out", out, "--collect", check=0).stdout
    )
    assert_same_tables(out, local)
    gaps = []
    for row in read_csv(out / "results.csv"):
        s = results.Summary.load(out / "points" / row["dir"]).data
        assert row["status"] == "ok" and s["finished"], row["dir"]
        assert s["dimension"] == "3" and s["parameters"]["dimension"] == 3
        assert s["cell"]["kind"] == "walls" and s["cell"]["depths"] == int(s["cell"]["gap"])
        gaps.append(s["cell"]["gap"])
    assert sorted(gaps) == [1.5, 2]
