# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Failing points: a LAMMPS error (dt = 0.5 passes the command-line checks, then the first impact
breaks the pair style's step_limit or overlap_limit check) and a timeout are recorded with their
log tails, the other points finish, the report lists the failures and the exit status is 1. Failed
points are kept on a rerun and redone with --retry-failed. failed.json says how the engine ended
(`ending`: the kind engines.classify reads from the engine's tag, and its message)."""

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))  # helpers, any import mode
from test_sweep import point_dirs, processes_in, read_csv, run_sweep  # noqa: E402

SET = ["--set", "f=1.0", "width=20", "h=2", "equilibrate=2", "blocks=2"]


def test_lammps_error_is_recorded_and_others_finish(tmp_path):
    out = tmp_path / "sweep"
    args = [
        "--grid",
        "dt=0.005,0.5",
        "s=5,10",
        *SET,
        "cycles=4",
        "--workers",
        "2",
        "--out",
        out,
        "--quiet",
    ]
    proc = run_sweep(*args, check=1)
    rows = {r["dir"]: r for r in read_csv(out / "results.csv")}
    assert len(rows) == 4
    for name, r in rows.items():
        d = out / "points" / name
        if r["dt"] == "0.5":
            assert r["status"] == "failed"
            assert "exit status 1" in r["error"] and "Pair gran/lj" in r["error"]
            assert r["flow"] == ""
            rec = json.loads((d / "failed.json").read_text())
            assert rec["status"] == "failed" and rec["returncode"] == 1
            assert rec["params"] == {
                "dt": "0.5",
                "s": r["s"],
                "f": "1",
                "width": "20",
                "h": "2",
                "equilibrate": "2",
                "blocks": "2",
                "cycles": "4",
            }
            assert any(l.startswith("ERROR") and "Pair gran/lj" in l for l in rec["log_tail"])
            assert rec["ending"]["kind"] in ("step_limit", "overlap_limit")
            assert "Pair gran/lj" in rec["ending"]["message"]
            assert not (d / "done.json").exists()
            assert name in proc.stdout  # the final report lists it
        else:
            assert r["status"] == "ok" and float(r["flow"]) == float(r["flow"])
            assert (d / "done.json").exists() and not (d / "failed.json").exists()
    assert "2 ok, 2 failed, 0 pending" in proc.stdout
    assert "failed points:" in proc.stdout

    # a rerun keeps the failures (not run again) and still exits 1 ...
    stamps = {
        d.name: (d / "failed.json").stat().st_mtime_ns
        for d in point_dirs(out)
        if (d / "failed.json").exists()
    }
    run_sweep(*args, check=1)
    assert stamps == {
        d.name: (d / "failed.json").stat().st_mtime_ns
        for d in point_dirs(out)
        if (d / "failed.json").exists()
    }
    # ... and --retry-failed runs them again (and they fail again)
    proc = run_sweep(*args, "--retry-failed", check=1)
    for name, stamp in stamps.items():
        assert (out / "points" / name / "failed.json").stat().st_mtime_ns != stamp
    assert "2 ok, 2 failed" in proc.stdout


def test_timeout_is_a_failure(tmp_path):
    out = tmp_path / "sweep"
    # cycles=300000 takes far longer than the 6 s allowed; cycles=4 well under. At f = 0.5, not
    # SET's 1.0: a layer shaken that hard throws a grain out of the box now and then (lost_grains)
    proc = run_sweep(
        "--grid",
        "cycles=4,300000",
        *[a if a != "f=1.0" else "f=0.5" for a in SET],
        "--timeout",
        "6",
        "--workers",
        "2",
        "--out",
        out,
        "--quiet",
        check=1,
    )
    rows = {r["cycles"]: r for r in read_csv(out / "results.csv")}
    assert rows["4"]["status"] == "ok"
    assert rows["300000"]["status"] == "failed" and "timeout after 6 s" in rows["300000"]["error"]
    assert 6 <= float(rows["300000"]["wall_time"]) < 40
    rec = json.loads((out / "points" / rows["300000"]["dir"] / "failed.json").read_text())
    assert rec["log_tail"], "the log tail of the stopped run is kept"
    assert rec["ending"]["kind"] == "timeout"
    assert "timeout" in proc.stdout
    assert processes_in(out) == []


# each forces one stop within a few steps of the tiny scene
FORCED = {
    "overlap_limit": ["overlap_limit=0.99"],  # resting contacts are closer than that
    "step_limit": ["f=2.0", "dt=0.02"],  # impacts that no step of 0.02 resolves
}


@pytest.mark.parametrize("kind", FORCED)
def test_a_forced_stop_is_recorded_with_its_kind(kind, tmp_path):
    out = tmp_path / "sweep"
    forced = FORCED[kind]
    rest = [a for a in SET[1:] if a.split("=")[0] not in {f.split("=")[0] for f in forced}]
    run_sweep(
        "--grid", "s=5", "--set", *rest, *forced, "cycles=4", "--out", out, "--quiet", check=1
    )
    (row,) = read_csv(out / "results.csv")
    assert row["status"] == "failed"
    rec = json.loads((out / "points" / row["dir"] / "failed.json").read_text())
    assert rec["ending"]["kind"] == kind
    assert f"[{kind}]" in rec["ending"]["message"] and rec["error"] == rec["ending"]["message"]
