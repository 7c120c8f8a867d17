# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Values checked before anything is built, as the deck checks them: integers in decimal only,
every derived quantity (steps per cycle, the run's length, the base's disk count, the box's
height) checked with the options that make it named, and a repeated option warned about with its
first value kept, as LAMMPS keeps the first -var."""

import math

import pytest

from tests.reference import kernel

TINY_RUN = dict(kernel.SMALL, cycles=2, equilibrate=0, blocks=1)


def refusal(tmp_path, **options):
    """The message of a refused run (exit status 2, nothing made), asked for quickly: a run that
    is accepted instead must not go on for years."""
    out = tmp_path / "out"
    res = kernel.run(out, timeout=20, **options)
    assert res.returncode == 2, (res.returncode, res.stdout[-500:])
    assert not out.exists()
    return res.stderr


@pytest.mark.parametrize("dt, n", [("1e-12", "2e+12"), ("1e-310", "inf"), ("1.9", "1")])
def test_a_time_step_outside_two_to_a_billion_steps_a_cycle_is_refused(tmp_path, dt, n):
    message = refusal(tmp_path, dt=dt)
    assert (
        f"options --f 0.5 and --dt {dt}: steps per cycle round(1/(f dt)) = {n}; allowed: an "
        "integer in [2, 1000000000], that is dt in (2e-09, 1.33333] for f = 0.5"
    ) in message, message


def test_a_run_longer_than_lammps_takes_is_refused_naming_cycles_f_and_dt(tmp_path):
    message = refusal(tmp_path, cycles=100000000, equilibrate=0, blocks=1)
    assert (
        "options --cycles 100000000, --f 0.5 and --dt 0.005: the run takes cycles x steps per "
        "cycle = 100000000 x 400 = 4e+10 steps; allowed: at most 2147483647"
    ) in message, message


@pytest.mark.parametrize("value", ["0x10", "2.0", "2e1", "1_000", " 10", "10 "])
def test_integers_are_decimal_integers_only(tmp_path, value):
    message = refusal(tmp_path, s=value)
    assert (
        f"option --s: value '{value}' is not a decimal integer; allowed: an integer in " in message
    )


@pytest.mark.parametrize("value", ["0x10", "0x1p-1", "inf", "nan"])
def test_reals_are_decimal_numbers_only(tmp_path, value):
    message = refusal(tmp_path, f=value)
    assert f"option --f: value '{value}' is not a decimal number" in message, message


def test_integers_are_recorded_as_json_numbers(tmp_path):
    kernel.run(tmp_path, **dict(TINY_RUN, s="+10", seed="0042")).check_returncode()
    parameters = kernel.summary(tmp_path)["parameters"]
    assert parameters["s"] == 10 and parameters["seed"] == 42
    assert parameters["dimension"] == 2  # a choice of two numbers: a number, as the deck's


@pytest.mark.parametrize(
    "options, named",
    [
        (dict(base_spacing=1e-300), "options --width 90, --s 20 and --base_spacing 1e-300: "),
        (dict(width=1e308), "options --width 1e+308, --s 20 and --base_spacing 0.165: "),
        (dict(g=1e-300), "options --h 4, --A 1, --f 0.5, --g 1e-300 and --tooth_height 2: "),
        (dict(y_top=1e300), "option --y_top: value '1e+300': "),
    ],
)
def test_a_size_out_of_bounds_names_the_options_that_make_it(tmp_path, options, named):
    message = refusal(tmp_path, **options)
    assert named in message and "allowed: " in message, message


def test_a_repeated_option_is_warned_about_and_its_first_value_kept(tmp_path):
    words = kernel.command(tmp_path, **TINY_RUN) + ["--s", "5", "--s=7"]
    res = kernel.subprocess.run(words, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    assert (
        "WARNING: sawtooth-ref: option --s is given 3 times: the first value (10) is kept, as "
        "LAMMPS keeps the first -var\n"
    ) in res.stderr
    s = kernel.summary(tmp_path)
    assert s["parameters"]["s"] == 10
    assert s["base_disks"] == base_disks(10) != base_disks(7), "the base of s = 10"


def base_disks(teeth, width=20, gentle=0.99, height=2.0, spacing=0.165):
    """docs/model.md: each edge of each tooth cut into round(length/spacing) intervals."""
    w = width / teeth
    edges = (math.hypot(gentle * w, height), math.hypot((1 - gentle) * w, height))
    return teeth * sum(max(1, round(e / spacing)) for e in edges)
