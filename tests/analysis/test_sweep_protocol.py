# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The sweep refuses, before it starts anything (exit status 2), a protocol that every point's
engine would refuse: blocks must divide cycles - equilibrate, and equilibrate < cycles."""

import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def sweep(out, *items, engine="launcher"):
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "analysis",
            "sweep",
            "--grid",
            "s=10,20",
            "--set",
            *items,
            "--engine",
            engine,
            "--out",
            str(out),
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
    )


@pytest.mark.parametrize(
    "engine, items, words",
    [
        (
            "launcher",
            ("cycles=10", "equilibrate=2", "blocks=3"),
            "blocks = 3 does not divide cycles - equilibrate",
        ),
        (
            "reference",
            ("cycles=10", "equilibrate=2", "blocks=3"),
            "blocks = 3 does not divide cycles - equilibrate",
        ),
        (
            "launcher",
            ("cycles=10", "equilibrate=10", "blocks=1"),
            "equilibrate = 10 must be smaller than cycles",
        ),
        (
            "launcher",
            ("cycles=25", "blocks=5"),
            "equilibrate = 100 must be smaller than cycles = 25",
        ),
    ],
)
def test_protocol_is_checked_up_front(tmp_path, engine, items, words):
    proc = sweep(tmp_path / "out", *items, engine=engine)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert words in proc.stderr
    assert not (tmp_path / "out").exists()
