# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Sweeps whose points run as replicas or to a target error (python3 -m analysis sweep
--replicas / --target-error, and reproduce's): results.csv carries the honest value, error,
converged flag and reason, cycles and replicas used, discarded start, correlation time and the
cycles a given error needs, on both engines; a target sweep records its target and resumes only as itself; bad targets (0, negative,
not a number, out of reach) get a clear message and a recorded reason, never an endless run."""

import json
import sys
import time
from pathlib import Path

import pytest

from analysis import engines, precision, replicas
from tests.support import commands

sys.path.insert(0, str(Path(__file__).resolve().parent))  # helpers, any import mode
from test_sweep import TINY, read_csv, run_sweep  # noqa: E402

KERNEL = ["--engine", "reference"]
HONEST = ["flow", "err", "converged", "reason", "flag", "error_from", "stopped_by", "replicas"]
HONEST += ["cycles_used", "start", "tau", "cycles_needed", "needed_for", "chi2_dof"]
ENGINE = ["block_flow", "block_err", "blocks_done", "levels_used", "dt_used"]


def kernel_built():
    return not engines.get("reference").missing()


needs_kernel = pytest.mark.skipif(not kernel_built(), reason="the reference kernel is not built")


@pytest.mark.parametrize("engine", ["reference", "launcher"])
def test_results_carry_the_honest_columns_on_both_engines(tmp_path, engine):
    if engines.get(engine).missing():
        pytest.skip(engines.get(engine).missing())
    out = tmp_path / "sweep"
    cycles = ["cycles=302", "equilibrate=2", "blocks=20"]
    tiny = [t for t in TINY if t.split("=")[0] not in ("cycles", "equilibrate", "blocks")]
    args = ["--grid", "s=5,20", "--set", *tiny, *cycles, "--engine", engine, "--out", out]
    run_sweep(*args, "--quiet", check=0)
    rows = read_csv(out / "results.csv")
    assert all(c in rows[0] for c in HONEST + ENGINE)
    profiles = read_csv(out / "profiles.csv")
    assert all(c in profiles[0] for c in ("v", "err", "converged", "block_v", "block_err"))
    for r in rows:
        assert (r["replicas"], r["stopped_by"], r["cycles_used"]) == ("1", "cycles", "302")
        assert r["error_from"] == "one run" and int(r["start"]) >= 2
        assert float(r["err"]) > 0 and float(r["tau"]) > 0
        assert float(r["needed_for"]) == precision.REFERENCE_ERROR
        assert float(r["cycles_needed"]) > int(r["start"])
        assert r["converged"] in ("True", "False") and (r["converged"] == "True") != bool(
            r["reason"]
        )


@needs_kernel
def test_a_point_of_replicas_combines_them_and_names_their_seeds(tmp_path):
    out = tmp_path / "sweep"
    tiny = [t for t in TINY if t.split("=")[0] not in ("cycles", "blocks")]
    run_sweep(
        *KERNEL,
        "--set",
        *tiny,
        "cycles=402",
        "blocks=20",
        "--replicas",
        "3",
        "--out",
        out,
        "--quiet",
        check=0,
    )
    (r,) = read_csv(out / "results.csv")
    assert (r["replicas"], r["error_from"], r["cycles_used"]) == ("3", "replicas", str(3 * 402))
    pdir = out / "points" / r["dir"]
    done = json.loads((pdir / "done.json").read_text())
    seeds = [run["seed"] for run in done["runs"]]
    assert len(set(seeds)) == 3 and seeds[0] == 12345
    assert [run["dir"] for run in done["runs"]] == [".", "replica1", "replica2"]
    for k, run in enumerate(done["runs"]):
        claim = json.loads((replicas.replica_dir(pdir, k) / "replica.json").read_text())
        assert claim["seed"] == run["seed"] and run["cycles"] == 402
    assert json.loads((out / "sweep.json").read_text())["definition"]["replicas"] == 3


@needs_kernel
def test_a_target_sweep_stops_its_points_records_its_target_and_resumes_as_itself(tmp_path):
    out = tmp_path / "sweep"
    args = [*KERNEL, "--grid", "s=5,20", "--set", *TINY, "--target-error", "0.05", "--out", out]
    t0 = time.time()
    run_sweep(*args, "--max-cycles", "3000", "--quiet", check=0)
    rows = read_csv(out / "results.csv")
    for r in rows:
        assert r["stopped_by"] == "target" and float(r["err"]) <= 0.05 and r["flag"] == ""
        assert int(r["replicas"]) >= 4 and float(r["needed_for"]) == 0.05
        done = json.loads((out / "points" / r["dir"] / "done.json").read_text())
        assert all(run["ended_by"] == "control" for run in done["runs"])
        assert int(r["cycles_used"]) == sum(run["cycles"] for run in done["runs"])
    definition = json.loads((out / "sweep.json").read_text())["definition"]
    assert definition["target"]["error"] == 0.05 and definition["target"]["max_cycles"] == 3000
    # the same command again: nothing runs; another target: refused, nothing touched
    stamp = (out / "results.csv").stat().st_mtime_ns
    again = run_sweep(*args, "--max-cycles", "3000", "--quiet", check=0)
    assert "2 ok, 0 failed, 0 pending" in again.stdout
    other = run_sweep(*args[:-4], "--target-error", "0.04", "--out", out, check=2)
    assert "holds a different sweep" in other.stderr and '"error": 0.05' in other.stderr
    assert (out / "results.csv").stat().st_mtime_ns > stamp - 1 and time.time() - t0 < 300


@pytest.mark.parametrize(
    "words, message",
    [
        (["--target-error", "0"], "--target-error 0.0: the error to reach must be a positive"),
        (["--target-error", "-0.01"], "--target-error -0.01: the error to reach"),
        (["--target-error", "nan"], "--target-error nan: the error to reach"),
        (["--target-error", "inf"], "--target-error inf: the error to reach"),
        (["--target-error", "0.01x"], "argument --target-error: invalid float value: '0.01x'"),
        (["--target-error", "0.01", "--target-level-error", "0"], "--target-level-error 0.0"),
        (["--max-cycles", "500"], "--max-cycles need --target-error"),
        (["--target-level-error", "0.01"], "--target-level-error need --target-error"),
        (["--target-error", "0.01", "--max-cycles", "100"], "--max-cycles 100: a replica runs"),
        (["--target-error", "0.01", "--replicas", "0"], "--replicas 0: must be between 1"),
        (["--replicas", "0"], "--replicas 0: must be at least 1"),
        (["--set", "control=stop"], "--set control: not a sweep variable"),
    ],
)
def test_bad_targets_stop_before_anything_starts(tmp_path, words, message):
    out = tmp_path / "sweep"
    proc = run_sweep(*KERNEL, "--set", *TINY, *words, "--out", out, check=2)
    assert message in proc.stderr
    assert not out.exists()


# The tiny point at f = 0.7: at f = 1.0 one grain in about 5 replicas of 5000 cycles flies above
# the box and the run stops on lost grains (replica 2 of the default seed at cycle 1336), so a
# replica that ran past the look on a busy machine failed the point. At f = 0.7 the default
# seed's first 8 replicas all run their 5000-cycle caps.
CALM = [t for t in TINY if not t.startswith("f=")] + ["f=0.7"]


@needs_kernel
def test_a_target_out_of_reach_ends_at_once_with_its_reason(tmp_path):
    out = tmp_path / "sweep"
    t0 = time.time()
    run_sweep(*KERNEL, "--set", *CALM, "--target-error", "1e-6", "--out", out, "--quiet", check=0)
    assert time.time() - t0 < 120  # the first look says it: the 5000-cycle caps are not run
    (r,) = read_csv(out / "results.csv")
    assert r["stopped_by"] == "cap" and "cap reached" in r["flag"]
    assert "unreachable within the caps" in r["reason"] and "--max-replicas 16" in r["reason"]
    # stopped at the first look, not at the caps: the replicas ran far less than their caps
    # (how far past the look each ran depends on how busy the machine is)
    assert int(r["cycles_used"]) < int(r["replicas"]) * precision.MAX_CYCLES / 2


@needs_kernel
def test_reproduce_draws_a_target_figure_with_what_its_error_bars_are(tmp_path):
    out = tmp_path / "rep"
    done = commands.analysis(
        "figure", "controls", "--tiny", *KERNEL, "--target-error", "0.05", "--out", out, timeout=600
    )
    assert done.returncode == 0, done.stderr[-2000:]
    table = out / "tiny_target0.05" / "figures" / "controls.csv"
    rows = read_csv(table)
    assert rows and all(r["error_from"] == "replicas" and int(r["replicas"]) >= 4 for r in rows)
    assert all(int(r["cycles_used"]) >= 4 * 202 for r in rows)
