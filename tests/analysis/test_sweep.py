# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis sweep: grid syntax, value checks, the progress bar, and bad command lines
(exit status 2, a message, nothing created). Also the helpers the other sweep tests use.

tests/analysis must not hold an __init__.py: with one, pytest's default import mode names this
package `analysis`, which the harness package of that name shadows (ModuleNotFoundError:
analysis.test_sweep). The other sweep test files import these helpers by file location."""

import csv
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from analysis import engines, parameters
from analysis.progress import Progress, format_duration
from analysis.sweep import grid

REPO = engines.REPO
# a tiny scene: 40 grains, 200 steps per cycle, 4 cycles, 2 blocks (well under a second)
TINY = ["f=1.0", "width=20", "h=2", "cycles=4", "equilibrate=2", "blocks=2"]


def sweep_cmd(*args):
    return [sys.executable, "-m", "analysis", "sweep", *map(str, args)]


def run_sweep(*args, timeout=300, check=None):
    """Runs the sweep command line; returns the CompletedProcess (text)."""
    proc = subprocess.run(
        sweep_cmd(*args),
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=timeout,
        stdin=subprocess.DEVNULL,
    )
    if check is not None:
        assert proc.returncode == check, (
            f"exit {proc.returncode}, expected {check}\n"
            f"stdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
        )
    return proc


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def without(rows, *keys):
    return [{k: v for k, v in r.items() if k not in keys} for r in rows]


def point_dirs(out):
    return sorted((Path(out) / "points").iterdir())


def processes_in(directory):
    """PIDs of processes whose working directory lies under directory (Linux /proc)."""
    directory = str(Path(directory).resolve())
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cwd = os.readlink(entry / "cwd")
            state = (entry / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z" and (cwd == directory or cwd.startswith(directory + "/")):
            found.append(int(entry.name))
    return found


# ------------------------------------------------------------------------------ unit tests


@pytest.fixture(scope="module")
def specs():
    return parameters.SPECS


def test_deck_variables_parsed(specs):
    text = (REPO / "inputs" / "parameters.lmp").read_text()
    n_index = sum(
        1
        for line in text.splitlines()
        if line.split()[:1] == ["variable"] and line.split()[2:3] == ["index"]
    )
    assert len(specs) == n_index
    assert specs["f"].type == "real" and specs["f"].low == 0 and specs["f"].low_open
    assert specs["s"].type == "int" and specs["s"].low == 1 and specs["s"].high == 100000
    assert specs["base"].type == "choice"
    assert specs["base"].choices == ("sawtooth", "symmetric", "flat")
    assert specs["overlap_limit"].high_open and specs["overlap_limit"].high == 1
    assert specs["nlevels"].default == "auto"


def test_ranges_inclusive_with_tolerance(specs):
    assert grid.parse_values(specs["f"], "0.3:0.7:0.1") == ["0.3", "0.4", "0.5", "0.6", "0.7"]
    assert grid.parse_values(specs["f"], "0.1:0.3:0.1") == ["0.1", "0.2", "0.3"]
    assert grid.parse_values(specs["s"], "5:40:5") == [str(x) for x in range(5, 41, 5)]
    assert grid.parse_values(specs["s"], "40:10:-10") == ["40", "30", "20", "10"]
    assert grid.parse_values(specs["f"], "0.5:0.5:0.1") == ["0.5"]
    assert grid.parse_values(specs["s"], "5,10,20,40") == ["5", "10", "20", "40"]
    assert grid.parse_values(specs["f"], "0.50,1.0,2") == ["0.5", "1", "2"]
    assert grid.parse_values(specs["base"], "flat,sawtooth") == ["flat", "sawtooth"]
    assert grid.parse_values(specs["nlevels"], "auto,30") == ["auto", "30"]


@pytest.mark.parametrize(
    "var,text,message",
    [
        ("f", "0.7:0.3:0.1", "empty range"),
        ("f", "0.3:0.7:0", "step"),
        ("f", "0.3:0.7", "START:STOP:STEP"),
        ("s", "abc", "not a decimal integer"),
        ("s", "2.5", "integer"),
        ("s", "0x10", "not a decimal integer"),
        ("s", "2.0", "not a decimal integer"),
        ("s", "2e1", "not a decimal integer"),
        ("s", "1_000", "not a decimal integer"),
        ("s", "5:4e1:5", "not a decimal integer"),
        ("f", "1_000", "not a number"),
        ("f", "0x1", "not a number"),
        ("f", "inf", "not a number"),
        ("s", "0", "integer in [1, 100000]"),
        ("f", "0", "(0, inf)"),
        ("overlap_limit", "1", "[0, 1)"),
        ("base", "zigzag", "one of sawtooth"),
        ("s", "5,,10", "empty value"),
        ("s", "5,5", "twice"),
    ],
)
def test_bad_values(specs, var, text, message):
    with pytest.raises(grid.UsageError, match=None) as e:
        grid.parse_values(specs[var], text)
    assert message in str(e.value)


def test_progress_bar_eta():
    t = [0.0]
    stream = io.StringIO()
    bar = Progress(10, done=2, failed=0, stream=stream, tty=False, clock=lambda: t[0])
    assert bar.eta() is None and "ETA --:--" in bar.line()
    t[0] = 30.0
    bar.update(done=4, failed=1, running=2)  # 3 finished in 30 s, 5 left -> 50 s
    assert bar.eta() == pytest.approx(50.0)
    assert "5/10 (4 ok, 1 failed, 2 running)" in stream.getvalue()
    assert "ETA 0:50" in stream.getvalue()
    bar.update(done=10, failed=0, running=0)
    assert bar.eta() == 0.0
    assert format_duration(3725) == "1:02:05" and format_duration(None) == "--:--"


# ------------------------------------------------------------------------------ command line


def reference_built():
    exe = engines.paths().get("reference") or ""
    return bool(exe) and Path(exe).is_file()


BAD = [
    (["--grid", "foo=1,2"], "unknown deck variable"),
    (["--grid", "f=0.7:0.3:0.1"], "empty range"),
    (["--grid", "s=abc"], "not a decimal integer"),
    (["--grid", "f=0.3:x:0.1"], "not a number"),
    (["--grid", "s=5", "--engine", "nope"], "unknown engine"),
    (["--grid", "s=2.5,5"], "integer"),
    (["--grid", "f=-1,0.5"], "(0, inf)"),
    (["--grid", "s=5", "--set", "out=/tmp/elsewhere"], "not a sweep variable"),
    (["--grid", "s=5", "--set", "s=10"], "more than once"),
    (["--grid", "s=5", "--set", "h=4,5"], "one value"),
    (["--grid", "base=zigzag"], "one of"),
    (["--grid", "s"], "NAME=VALUE"),
    (["--grid", "s=5", "--workers", "0"], "at least 1"),
    (["--grid", "s=5", "--print-cluster-command"], "needs --partitions"),
    (["--grid", "s=5", "--partitions", "2", "--engine", "reference"], "launcher or plugin"),
    (["--grid", "s=5", "--partitions", "2", "--retry-step-limit"], "not with --partitions"),
    (["--grid", "s=5", "--workers", "two"], "invalid int value"),  # argparse
]


@pytest.mark.parametrize("args,message", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_command_line(tmp_path, args, message):
    out = tmp_path / "sweep"
    proc = run_sweep(*args, "--out", out, timeout=60)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert message in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not out.exists()


def test_reference_not_built(tmp_path):
    if reference_built():
        pytest.skip("the reference kernel is built in this build directory")
    out = tmp_path / "sweep"
    proc = run_sweep("--grid", "s=5,10", "--engine", "reference", "--out", out, timeout=60)
    assert proc.returncode == 2
    assert "reference kernel not built" in proc.stderr
    assert not out.exists()


def test_sweep_on_the_plugin_host_of_a_year(tmp_path):
    """plugin:YEAR is an engine name like any other: the sweep estimates its points (by the
    plugin's rate) and runs them on that host."""
    hosts = list(engines.paths().get("hosts") or {})
    if "2025" not in hosts:
        pytest.skip(f"no PLUGIN host of LAMMPS 2025 configured (hosts: {hosts})")
    out = tmp_path / "sweep"
    run_sweep("--grid", "s=5", "--set", *TINY, "--engine", "plugin:2025", "--out", out, check=0)
    (row,) = read_csv(out / "results.csv")
    assert row["status"] == "ok" and float(row["flow"]) == float(row["flow"])
    (pdir,) = point_dirs(out)
    point = json.loads((pdir / "point.json").read_text())
    assert point["engine"] == "plugin:2025"
    assert point["command"][0] == engines.get("plugin:2025").host()["lmp"]


def test_other_sweep_in_out_is_refused(tmp_path):
    out = tmp_path / "sweep"
    # --print-cluster-command records the sweep (sweep.json, point directories) and runs nothing
    run_sweep(
        "--grid",
        "s=5,10",
        "--set",
        *TINY,
        "--partitions",
        "2",
        "--print-cluster-command",
        "--out",
        out,
        check=0,
        timeout=60,
    )
    before = sorted((p, p.stat().st_mtime_ns) for p in out.rglob("*"))
    definition = json.loads((out / "sweep.json").read_text())["definition"]
    assert definition["grid"] == [["s", ["5", "10"]]]
    for args in (
        ["--grid", "s=5,20"],
        ["--grid", "s=5,10", "seed=1,2"],
        ["--grid", "s=5,10", "--engine", "plugin"],
    ):
        proc = run_sweep(*args, "--set", *TINY, "--out", out, timeout=60)
        assert proc.returncode == 2
        assert "holds a different sweep" in proc.stderr
    after = sorted((p, p.stat().st_mtime_ns) for p in out.rglob("*"))
    assert after == before


def test_non_sweep_directory_is_refused(tmp_path):
    out = tmp_path / "busy"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    proc = run_sweep("--grid", "s=5", "--set", *TINY, "--out", out, timeout=60)
    assert proc.returncode == 2 and "holds no sweep" in proc.stderr
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
