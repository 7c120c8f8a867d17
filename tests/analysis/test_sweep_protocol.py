# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The sweep refuses, before it starts anything (exit status 2), what every point's engine would
refuse (ENGINE_CONTRACT.md section 6), naming the variables that cause it: blocks must divide
cycles - equilibrate, equilibrate < cycles, steps per cycle round(1/(f dt)) in [2, 1e9],
cycles x steps per cycle below 2^31 - 1, the box below 1e9 high, the base below 1e7 disks."""

import pytest

from tests.support import commands


def sweep(out, *items, engine="launcher"):
    return commands.analysis(
        "sweep", "--grid", "s=10,20", "--set", *items, "--engine", engine, "--out", out, timeout=120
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


# the derived quantities, each with the variables that make it named
DERIVED = [
    (("dt=1e-12",), "f = 0.5, dt = 1e-12: round(1/(f dt)) = 2e+12 steps per cycle"),
    (("f=0.9", "dt=1"), "f = 0.9, dt = 1: round(1/(f dt)) = 1 steps per cycle"),
    (("f=0.5", "dt=1e-9", "cycles=200", "equilibrate=0"), "f = 0.5, dt = 1e-09: round"),
    (
        ("cycles=10000000", "equilibrate=0"),
        "cycles = 10000000, f = 0.5, dt = 0.005: cycles x steps per cycle",
    ),
    (("g=1e-300",), "h = 4, A = 1, f = 0.5, g = 1e-300, tooth_height = 2: the box"),
    (("A=1e200",), "tooth_height = 2: the box would be"),
    (("width=1e308",), "width = 1e+308, s = 10, base_spacing = 0.165: the base would have"),
    (("base_spacing=1e-300",), "base_spacing = 1e-300: the base would have"),
    (("width=2000000", "base=flat"), "below 1e+07"),
]


@pytest.mark.parametrize("engine", ["launcher", "reference"])
@pytest.mark.parametrize("items, words", DERIVED, ids=[" ".join(i) for i, _ in DERIVED])
def test_derived_quantities_are_checked_up_front(tmp_path, engine, items, words):
    proc = sweep(tmp_path / "out", *items, engine=engine)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert words in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "out").exists()
