# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis compare: z of two runs' points against what honest errors give (for
single runs the standard normal; for replica sets never more spread than it), points without
flow and lower bounds apart, a disagreement shown, bad input named."""

import csv
import math
import subprocess
import sys

import numpy as np
import pytest

from analysis import compare
from analysis.paths import REPO
from analysis.sweep.store import RESULT_FIELDS

GRID = [(f, s) for f in ("0.4", "0.5", "0.6") for s in ("10", "20", "30", "40")]


def write_sweep(directory, flows, errs, converged=None, replicas=1):
    """A results.csv of the grid with the given flows and errors (every point finished)."""
    directory.mkdir(parents=True)
    with open(directory / "results.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["point", "dir", "f", "s", "h"] + RESULT_FIELDS)
        for i, ((f, s), v, e) in enumerate(zip(GRID, flows, errs)):
            fields = dict.fromkeys(RESULT_FIELDS, "")
            ok = True if converged is None else converged[i]
            fields.update(flow=repr(v), err=repr(e), converged=str(ok), status="ok")
            fields.update(replicas=str(replicas), flag="" if ok else "not converged")
            w.writerow([i, f"p{i:04d}", f, s, "4"] + [fields[k] for k in RESULT_FIELDS])


def run(*args):
    return subprocess.run(
        [sys.executable, "-m", "analysis", "compare", *map(str, args)],
        cwd=REPO,
        capture_output=True,
        text=True,
    )


def test_single_runs_of_honest_errors_give_the_standard_normal():
    z = compare.honest_z(1, 1)
    # a single run's error is its own: z is normal with unit variance (tails 4.55 % and 0.27 %)
    assert math.sqrt(np.mean(z**2)) == pytest.approx(1.0, abs=0.04)
    assert np.mean(np.abs(z) > 2) == pytest.approx(math.erfc(2 / math.sqrt(2)), abs=0.012)


def test_replica_sets_are_never_more_spread_than_the_normal():
    # the estimator never reports less than the within-run error and widens it by the Student
    # factor of few replicas: honest z is narrower than the standard normal, less so with more
    rms = {r: math.sqrt(np.mean(compare.honest_z(r, r) ** 2)) for r in (2, 4, 16)}
    assert 0.6 < rms[2] < rms[4] < rms[16] < 1.0


def test_the_same_points_agree_and_a_shift_shows(tmp_path):
    rng = np.random.default_rng(7)
    truth = rng.uniform(-0.1, 0.1, len(GRID))
    err = np.full(len(GRID), 0.004)
    write_sweep(tmp_path / "a" / "sweeps" / "fig2", truth + rng.normal(0, 0.004, len(GRID)), err)
    write_sweep(tmp_path / "b" / "sweeps" / "fig2", truth + rng.normal(0, 0.004, len(GRID)), err)
    write_sweep(tmp_path / "c" / "fig2", truth + 0.004 * 4 * math.sqrt(2), err)  # 4 combined errors
    same = compare.compare(*(compare.read_points(tmp_path / d / "sweeps" / "fig2") for d in "ab"))
    z = [x[0] for x in same["z"]]
    assert len(z) == len(GRID) and np.sqrt(np.mean(np.square(z))) < 2
    shifted = compare.compare(
        compare.read_points(tmp_path / "a" / "sweeps" / "fig2"),
        compare.read_points(tmp_path / "c" / "fig2"),
    )
    stats = compare.agreement([x[0] for x in shifted["z"]], shifted["replicas"])
    assert stats["over2"] >= len(GRID) - 2 and stats["mean"] < -2.5
    res = run(tmp_path / "a", tmp_path / "c")  # a reproduce output against a directory of sweeps
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith(f"fig2: {len(GRID)} points") and " s=" in res.stdout
    assert "h=4" not in res.stdout  # what every point shares does not name one


def test_points_without_flow_and_lower_bounds_are_apart(tmp_path):
    flows = np.linspace(-0.05, 0.05, len(GRID))
    errs = np.full(len(GRID), 0.003)
    errs[:3] = 1e-10  # three points below take-off: round-off
    converged = [True] * len(GRID)
    converged[5] = False
    write_sweep(tmp_path / "a", flows, errs, replicas=4)
    write_sweep(tmp_path / "b", flows + 0.001, errs, converged, replicas=4)
    c = compare.compare(compare.read_points(tmp_path / "a"), compare.read_points(tmp_path / "b"))
    assert c["no_flow"] == 3 and len(c["unconverged"]) == 1 and len(c["z"]) == len(GRID) - 4
    assert c["replicas"] == [(4, 4)] * (len(GRID) - 4)
    res = run(tmp_path / "a", tmp_path / "b")
    assert "3 without flow" in res.stdout and "lower bound: z" in res.stdout


@pytest.mark.parametrize(
    "which, message",
    [
        ("empty", "a = "),
        ("names", "a and b hold no sweep of the same name"),
        ("worst", "--worst = -1 is not allowed; it must be an integer >= 0"),
    ],
)
def test_bad_input_is_named(tmp_path, which, message):
    write_sweep(tmp_path / "b" / "fig2", [0.01] * len(GRID), [0.001] * len(GRID))
    write_sweep(tmp_path / "c" / "fig3", [0.01] * len(GRID), [0.001] * len(GRID))
    (tmp_path / "empty").mkdir()
    a = {"empty": tmp_path / "empty", "names": tmp_path / "c", "worst": tmp_path / "b"}[which]
    extra = ["--worst", "-1"] if which == "worst" else []
    res = run(a, tmp_path / "b", *extra)
    assert res.returncode == 2 and message in res.stderr and res.stdout == ""
