# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The parts of the Slurm path that need no scheduler: the cost model against the grains and
steps an engine reports, batches of about the target work (longest first), time limits, the job
script written by --slurm (options passed through, install paths exported), bad Slurm options
(exit status 2, nothing created) and the longest-first order of the local path."""

import json
import math
import random
import sys
from pathlib import Path

import pytest

from analysis import cost, engines
from analysis.sweep import core, local, slurm

sys.path.insert(0, str(Path(__file__).resolve().parent))  # helpers, any import mode
from test_sweep import TINY, run_sweep  # noqa: E402

KERNEL = ["--engine", "reference"]


def kernel_built():
    return Path(engines.paths().get("reference") or "").is_file()


@pytest.mark.skipif(not kernel_built(), reason="the reference kernel is not built")
@pytest.mark.parametrize(
    "values",
    [
        {"h": 2, "width": 20, "f": 1.0, "dt": 0.005, "cycles": 4},
        {"h": 3, "width": 17.6, "f": 0.7, "dt": 0.004, "cycles": 6},  # round(1/(f dt)) = 357
        {"h": 1, "width": 33, "f": 0.9, "dt": 0.009, "cycles": 8},  # 123.5 -> 123 steps
        {"h": 2, "width": 12, "f": 1.0, "dt": 0.005, "cycles": 4, "dimension": 3, "gap": 2.5},
        {"h": 1, "width": 10.5, "f": 1.0, "dt": 0.005, "cycles": 4, "dimension": 3},  # gap 1.05
        {
            "h": 2,
            "width": 12,
            "f": 1.0,
            "dt": 0.005,
            "cycles": 4,
            "dimension": 3,
            "cell": "periodic",
            "gap": 3.3,
        },
        {
            "h": 2,
            "width": 12,
            "f": 1.0,
            "dt": 0.005,
            "cycles": 4,
            "dimension": 3,
            "cell": "slab",
            "gap": 4,
        },
    ],
)
def test_cost_counts_what_the_engine_runs(tmp_path, values):
    # overlap_limit and step_limit 0: the coarse time steps here must not stop the run
    run = engines.get("reference").run_scene(
        {
            **values,
            "equilibrate": values["cycles"] // 2,
            "blocks": 1,
            "overlap_limit": 0,
            "step_limit": 0,
        },
        tmp_path / "run",
        timeout=120,
    )
    s = run.check().summary()
    assert cost.grains(values) == s.grains
    assert cost.steps(values) == s.steps_done
    assert cost.grain_steps(values) == s.grain_steps


def test_estimate_scales_with_the_work():
    base = {"h": 4, "width": 90, "f": 0.5, "dt": 0.005, "cycles": 1000}
    kernel, launcher = engines.get("reference"), engines.get("launcher")
    t = cost.seconds(base, kernel) - cost.STARTUP["reference"]
    assert t == pytest.approx(360 * 400000 / cost.RATE["reference"])
    for key, factor in (("h", 2), ("width", 2), ("cycles", 3)):
        more = {**base, key: base[key] * factor}
        assert cost.seconds(more, kernel) - cost.STARTUP["reference"] == pytest.approx(factor * t)
    assert cost.seconds({**base, "f": 0.25}, launcher, ranks=2) - cost.STARTUP[
        "launcher"
    ] == pytest.approx(360 * 800000 / cost.RATE["launcher"] / 2)
    # every PLUGIN host of a LAMMPS year is estimated as the plugin engine
    assert cost.seconds(base, engines.get("plugin:2025")) == cost.seconds(
        base, engines.get("plugin")
    )
    # a measured speed at steady state: the start-up is taken off the wall time, and a run whose
    # integration took less than cost.STEADY seconds does not count (it measures the start-up)
    startup = cost.STARTUP["reference"]
    steady = [(base, 1, 10.0), (base, 2, 4.0), (base, 1, startup + cost.STEADY - 0.1)]
    assert cost.measured_rate(steady, kernel) == pytest.approx(360 * 400000 / (10.0 - startup))
    assert cost.measured_rate([(base, 1, 1.0)], kernel) is None


def test_batches_hold_the_target_work_longest_first():
    rng = random.Random(7)
    for trial in range(200):
        n = rng.randint(1, 60)
        est = {i: rng.choice([1, 5, 20]) * rng.uniform(0.5, 2.0) for i in range(n)}
        target = rng.uniform(3, 200)
        batches = slurm.make_batches(est, target)
        flat = [i for b in batches for i in b]
        assert sorted(flat) == list(range(n)), "every point exactly once"
        total = sum(est.values())
        # a point longer than the target fills a batch of its own
        assert len(batches) == min(
            n, max(1, math.ceil(sum(min(e, target) for e in est.values()) / target - 1e-9))
        )
        biggest = max(est.values())
        for b in batches:
            assert [est[i] for i in b] == sorted((est[i] for i in b), reverse=True)
            # a batch is filled only while it is the lightest, so at most the mean plus a point
            assert sum(est[i] for i in b) <= total / len(batches) + biggest + 1e-9
        assert batches[0][0] == max(est, key=lambda i: est[i])


def test_a_long_point_gets_a_task_of_its_own():
    assert slurm.make_batches({0: 1.0, 1: 100.0, 2: 1.0, 3: 1.0}, 50.0) == [[1], [0, 2, 3]]
    assert slurm.make_batches({0: 1.0, 1: 2.0}, 1e9) == [[1, 0]]


def test_time_limits():
    assert slurm.slurm_time(1) == "0-00:01:00"
    assert slurm.slurm_time(61) == "0-00:02:00"
    assert slurm.slurm_time(86400) == "1-00:00:00"
    assert slurm.slurm_time(90061) == "1-01:02:00"
    assert slurm.point_timeout(100.0) == cost.timeout(100.0) == 360.0
    assert slurm.point_timeout(100.0, 50) == 50
    assert slurm.array_spec(6) == "0-5" and slurm.array_spec(6, 2) == "0-5%2"


@pytest.mark.skipif(not kernel_built(), reason="the reference kernel is not built")
def test_job_script_and_batches(tmp_path, monkeypatch):
    monkeypatch.setenv("SAWTOOTH_BUILD", str(engines.build_dir()))
    out = tmp_path / "sweep"
    proc = run_sweep(
        *KERNEL,
        "--grid",
        "cycles=4,8,16,32",
        "--set",
        *[t for t in TINY if not t.startswith("cycles=")],
        "--out",
        out,
        "--slurm",
        "--timeout",
        "100",
        "--qos",
        "short",
        "--sbatch=--constraint=avx2",
        "--setup",
        "module load openmpi",
        "--time-limit",
        "2:00:00",
        check=0,
    )
    job = out / "slurm" / "job1"
    script = (job / "job.sh").read_text()
    assert f"{job / 'job.sh'}: 4 points in 1 array tasks" in proc.stdout
    for line in (
        "#SBATCH --array=0-0",
        "#SBATCH --qos=short",
        "#SBATCH --constraint=avx2",
        "#SBATCH --time=2:00:00",
        "module load openmpi",
        f"export SAWTOOTH_BUILD={engines.build_dir()}",
        f"#SBATCH --output={job / 'logs'}/task-%a.out",
    ):
        assert line + "\n" in script, line
    assert script.rstrip().endswith(f'-m analysis.sweep.slurm run {job} "$SLURM_ARRAY_TASK_ID"')
    (batch,) = json.loads((job / "batches.json").read_text())["batches"]
    assert [e["dir"].split("_")[1] for e in batch] == ["cycles32", "cycles16", "cycles8", "cycles4"]
    assert all(e["timeout"] == 100 for e in batch)
    # each command is the local path's, for the point's own directory
    assert batch[0]["command"][0] == engines.paths()["reference"]
    assert batch[0]["command"][-2:] == ["--out", str(out / "points" / batch[0]["dir"])]
    assert not (job / "job_id").exists()
    # written again: the points are not queued (no job id), so a second job gets them all
    run_sweep(
        *KERNEL,
        "--grid",
        "cycles=4,8,16,32",
        "--set",
        *[t for t in TINY if not t.startswith("cycles=")],
        "--out",
        out,
        "--slurm",
        check=0,
    )
    assert (out / "slurm" / "job2" / "batches.json").exists()


@pytest.mark.parametrize(
    "args, message",
    [
        (["--slurm", "--partitions", "2"], "--slurm and --partitions exclude each other"),
        (["--status", "--collect"], "--status and --collect exclude each other"),
        (["--slurm", "--task-work", "0"], "--task-work must be positive"),
        (["--slurm", "--max-running", "0"], "--max-running must be at least 1"),
        (["--slurm", "--time-limit", "1h"], "--time-limit 1h: a Slurm time"),
        (["--slurm", "--sbatch", "mem=2G"], "--sbatch 'mem=2G': one sbatch option"),
    ],
)
def test_bad_slurm_options(tmp_path, args, message):
    out = tmp_path / "sweep"
    proc = run_sweep("--grid", "s=5,10", "--set", *TINY, "--out", out, *args, check=2)
    assert message in proc.stderr
    assert not (out / "slurm").exists()


@pytest.mark.skipif(not kernel_built(), reason="the reference kernel is not built")
def test_local_sweep_runs_longest_first(tmp_path):
    out = tmp_path / "sweep"
    run_sweep(
        *KERNEL,
        "--grid",
        "cycles=4,8,16",
        "h=2,3",
        "--set",
        *[t for t in TINY if t.split("=")[0] not in ("cycles", "h")],
        "--out",
        out,
        "--quiet",
        check=0,
    )
    started = sorted(
        ((d / "point.json").stat().st_mtime_ns, d.name) for d in (out / "points").iterdir()
    )
    order = [name.split("_", 1)[1] for _, name in started]
    # cost h x cycles: 48, 32, 24, 16, 12, 8 (grid order would start with cycles4_h2)
    assert order == [
        "cycles16_h3",
        "cycles16_h2",
        "cycles8_h3",
        "cycles8_h2",
        "cycles4_h3",
        "cycles4_h2",
    ]


@pytest.mark.skipif(not kernel_built(), reason="the reference kernel is not built")
def test_point_states_from_markers_and_scheduler(tmp_path):
    """--status classification, with the scheduler's answers given: a marker decides unless a
    live task will still run the point; no marker and no live task is missing."""
    out = tmp_path / "sweep"
    args = [*KERNEL, "--grid", "s=5,10,20,40,45", "--set", *TINY, "--out", out]
    run_sweep(*args, "--slurm", "--task-work", "1e-3", check=0)  # one point per task
    (out / "slurm" / "job1" / "job_id").write_text("41\n")
    s = core.Sweep.load(out)
    job = slurm.jobs_of(out)[0]
    task = job.task_of()
    pts = {p.name.split("_")[1]: p for p in s.points}
    recs = {pts["s5"].index: {"status": "ok"}, pts["s10"].index: {"status": "failed"}}
    # the task of s20 runs it (its point.json carries the task's tag), s40 waits, s45's task
    # was cancelled before it got there
    local.prepare_point(s, pts["s20"], [], {"slurm_job": f"41_{task[pts['s20'].index]}"})
    states = {
        ("41", task[pts["s5"].index]): "COMPLETED",
        ("41", task[pts["s10"].index]): "FAILED",
        ("41", task[pts["s20"].index]): "RUNNING",
        ("41", task[pts["s40"].index]): "PENDING",
        ("41", task[pts["s45"].index]): "CANCELLED",
    }
    got = {name: slurm.point_states(s, recs, [job], states)[p.index][0] for name, p in pts.items()}
    assert got == {
        "s5": "done",
        "s10": "failed",
        "s20": "running",
        "s40": "pending",
        "s45": "missing",
    }
    # a retry job queued for the failed point: pending until its task has run it
    retry = slurm.Job(out / "slurm" / "job2", "42", True, [[{"point": pts["s10"].index}]])
    assert (
        slurm.point_states(s, recs, [job, retry], {**states, ("42", 0): "PENDING"})[
            pts["s10"].index
        ][0]
        == "pending"
    )
    recs[pts["s10"].index] = {"status": "failed", "slurm_job": "42_0"}
    assert (
        slurm.point_states(s, recs, [job, retry], {**states, ("42", 0): "RUNNING"})[
            pts["s10"].index
        ][0]
        == "failed"
    )
    # nothing known to the scheduler any more (purged): markers decide, the rest is missing
    assert sorted(v[0] for v in slurm.point_states(s, recs, [job], {}).values()) == [
        "done",
        "failed",
        "missing",
        "missing",
        "missing",
    ]
