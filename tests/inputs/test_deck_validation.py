# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""-var overrides of the deck take effect; every invalid deck value stops LAMMPS with an ERROR
naming the value, a non-zero exit, and no summary.json."""

import math
import re

import numpy as np
import pytest

from analysis import lammps_files, parameters
from analysis.lammps_files import read_dump
from tests.support import hosts, scene
from tests.support.scene import Profile

SMALL = dict(s=10, h=1, width=30, cycles=4, equilibrate=2, blocks=2)


def test_overrides_take_effect(tmp_path):
    v = dict(
        h=3,
        width=30.5,
        s=5,
        f=0.25,
        cycles=2,
        equilibrate=1,
        blocks=1,
        dz=0.8,
        seed=7,
        gamma_n=4.0,
        dump_every=100,
        image="yes",
    )
    res = scene.run_scene(tmp_path, **v).check()
    summ = scene.summary(tmp_path)
    assert summ["grains"] == 3 * 30
    assert summ["steps_per_cycle"] == 800 == parameters.steps_per_cycle(0.25, scene.DEFAULTS["dt"])
    assert summ["dt_used"] == pytest.approx(0.005, rel=1e-12)
    assert summ["cycles"] == 2 and summ["equilibrate"] == 1 and summ["blocks"] == 1
    # nlevels auto = ceil((H + 3 h + 10)/dz) = ceil(21/0.8) = 27
    assert summ["parameters"]["nlevels"] == 27 and len(summ["levels"]) == 27
    assert summ["levels"][3]["z"] == pytest.approx(3.5 * 0.8)
    for k in ("h", "width", "s", "f", "dz", "seed", "gamma_n"):
        assert summ["parameters"][k] == pytest.approx(v[k]), k
    m = re.search(r"base disks = (\d+)", res.stdout)
    assert int(m.group(1)) == Profile(30.5, 5).total
    # a restart file at the end of the one block (cycles 1..2), trajectory every 100 steps,
    # final snapshot
    assert "restart.1600" in {p.name for p in tmp_path.glob("restart.*")}
    steps, _ = lammps_files.read_dump_frames(tmp_path / "trajectory.dump")
    assert np.array_equal(steps, np.arange(0, 1601, 100))
    snap = read_dump(tmp_path / "snapshot.dump")
    assert set(snap) == {"id", "type", "x", "y", "radius", "vx", "vy", "omegaz"}
    assert (snap["type"] == 1).sum() == 90
    assert "Gamma = A (2 pi f)^2 / g = %.4f" % ((2 * math.pi * 0.25) ** 2 / 5) in res.stdout


def test_dt_override_adjusts_to_whole_cycles(tmp_path):
    """dt 0.004, f 0.3: 1/(f dt) = 833.33 -> 833 steps, dt_used = 1/(0.3 * 833)."""
    scene.run_scene(
        tmp_path, **dict(SMALL, dt=0.004, f=0.3, cycles=1, equilibrate=0, blocks=1)
    ).check()
    summ = scene.summary(tmp_path)
    assert summ["steps_per_cycle"] == 833
    assert summ["dt_used"] == pytest.approx(1 / (0.3 * 833), rel=1e-11)


def test_nlevels_override(tmp_path):
    res = scene.run_scene(tmp_path, **dict(SMALL, nlevels=12))
    assert res.returncode == 0, "-var nlevels 12 fails:\n" + res.output[-800:]
    summ = scene.summary(tmp_path)
    assert summ["parameters"]["nlevels"] == 12 and len(summ["levels"]) == 12


def test_restart_every_and_thermo_cycles_overrides(tmp_path):
    """restart_every 1: a restart file at the end of every measured cycle (at least), evenly
    spaced, the last at the end of the run; thermo_cycles 1: a progress line every cycle."""
    scene.run_scene(
        tmp_path, **dict(SMALL, cycles=6, restart_every=1, restarts="all", thermo_cycles=1)
    ).check()
    steps = sorted(int(p.suffix[1:]) for p in tmp_path.glob("restart.*"))
    assert {1200, 1600, 2000, 2400} <= set(steps) and steps[-1] == 2400
    assert np.all(np.diff(steps) == 400)
    thermo = lammps_files.read_thermo(tmp_path / "log.lammps")
    assert list(thermo["Step"]) == [0, 400, 800, 1200, 1600, 2000, 2400]


# (variable, value, text the ERROR must contain)
BAD = [
    ("s", "0", "s = 0"),
    ("s", "-3", "s = -3"),
    ("s", "2.5", "s = 2.5"),
    ("s", "abc", "s = abc"),
    ("h", "0", "h = 0"),
    ("h", "1.5", "h = 1.5"),
    ("f", "0", "f = 0"),
    ("f", "-0.5", "f = -0.5"),
    ("f", "abc", "f = abc"),
    ("dt", "0", "dt = 0"),
    ("dt", "-0.005", "dt = -0.005"),
    ("blocks", "0", "blocks = 0"),
    ("blocks", "1.5", "blocks = 1.5"),
    ("dz", "0", "dz = 0"),
    ("dz", "-1.2", "dz = -1.2"),
    ("cycles", "0", "cycles = 0"),
    ("equilibrate", "4", "equilibrate = 4"),
    ("equilibrate", "-1", "equilibrate = -1"),
    ("strata", "maybe", "strata = maybe"),
    ("base", "zigzag", "base = zigzag"),
    ("mirror", "maybe", "mirror = maybe"),
    ("arms", "sideways", "arms = sideways"),
    ("image", "maybe", "image = maybe"),
    ("resume", "maybe", "resume = maybe"),
    ("gentle", "1.5", "gentle = 1.5"),
    ("width", "0", "width = 0"),
    ("width", "0.5", "width = 0.5"),  # no grain column fits
    ("base_d", "0", "base_d = 0"),
    ("dmin", "0", "dmin = 0"),
    ("dmin", "1.1", "dmin = 1.1"),  # above the length unit (the largest grain)
    ("dmax", "0.85", "dmax_minus_dmin"),  # dmax below dmin = 0.9
    ("A", "-1", "A = -1"),
    ("g", "-5", "g = -5"),
    ("mu", "-0.5", "mu = -0.5"),
    ("gamma_n", "nan", "gamma_n = nan"),
    ("eps", "0", "eps = 0"),
    ("seed", "0", "seed = 0"),
    ("dump_every", "-1", "dump_every = -1"),
    ("overlap_limit", "1", "overlap_limit = 1"),
    ("skin", "0", "skin = 0"),
    ("nlevels", "0", "nlevels = 0"),
    ("nlevels", "abc", "nlevels = abc"),
    # integers are decimal integers only
    ("s", "0x10", "s = 0x10 is not allowed; it must be an integer in"),
    ("cycles", "4.0", "cycles = 4.0 is not allowed; it must be an integer in"),
    ("cycles", "2e1", "cycles = 2e1 is not allowed; it must be an integer in"),
    ("seed", "1_000", "seed = 1_000 is not allowed; it must be an integer in"),
    ("f", "0x1p-1", "f = 0x1p-1 is not allowed; it must be a finite number in"),
    # derived quantities, with the variables that cause them named
    ("f", "150", "one_over_f_dt = 1.3333333333333334814 (from f = 150, dt = 0.005) is not"),
    ("dt", "1e-12", "one_over_f_dt = 2000000000000 (from f = 0.5, dt = 1e-12) is not allowed"),
    ("width", "1e308", "base_disk_count = inf (from width = 1e308, s = 10, base_spacing = 0.165)"),
    ("base_spacing", "1e-300", "(from width = 30, s = 10, base_spacing = 1e-300) is not allowed"),
    ("A", "1e300", "box_height = inf (from h = 1, A = 1e300, f = 0.5, g = 5.0, tooth_height"),
    ("g", "1e-300", "(from h = 1, A = 1.0, f = 0.5, g = 1e-300, tooth_height = 2.0) is not"),
    ("tooth_height", "1e9", "box_height = "),
    ("dz", "1e-300", "auto_levels = 1.5"),
    ("blocks", "3", "block_cycles = 0.66666666666666662966 (from cycles = 4, equilibrate = 2, "),
]


@pytest.mark.parametrize("name,value,message", BAD, ids=[f"{b[0]}={b[1]}" for b in BAD])
def test_invalid_value_stops_with_named_error(tmp_path, name, value, message):
    """Before anything is built or written: no box, no atom, no file in the output directory."""
    res = scene.run_scene(tmp_path, **{**SMALL, name: value})
    assert res.returncode != 0, f"-var {name} {value}: exit code 0"
    assert "ERROR" in res.output, res.output[-1500:]
    assert message in res.output, res.output[-1500:]
    assert "Created orthogonal box" not in res.output and "Created 1 atoms" not in res.output
    assert {p.name for p in tmp_path.iterdir()} <= {"log.lammps"}


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("engine", hosts.MODES)
@pytest.mark.parametrize(
    "name, value, message",
    [
        ("s", "0x10", "s = 0x10 is not allowed; it must be an integer in [1, 100000]"),
        ("dt", "1e-12", "one_over_f_dt = 2000000000000 (from f = 0.5, dt = 1e-12) is not"),
        ("blocks", "3", "block_cycles = 0.66666666666666662966 (from cycles = 4, "),
    ],
    ids=["integer", "derived", "blocks"],
)
def test_values_are_checked_alike_on_every_host(engine, ranks, name, value, message, tmp_path):
    scene.needs(engine)
    res = scene.run_scene(tmp_path, engine=engine, np=ranks, **{**SMALL, name: value})
    assert res.returncode != 0 and message in res.output, res.output[-1500:]
    assert "Created orthogonal box" not in res.output
    assert {p.name for p in tmp_path.iterdir()} <= {"log.lammps"}


def test_cycles_times_steps_past_lammps_s_run_limit_stops_naming_them(tmp_path):
    """LAMMPS runs at most 2^31 - 1 steps: cycles x round(1/(f dt)) beyond it is refused with the
    variables named, before anything is built (not as "Invalid run command upto value")."""
    res = scene.run_scene(tmp_path, **dict(SMALL, cycles=100000000, equilibrate=0, blocks=1))
    assert res.returncode != 0
    assert (
        "nsteps = 40000000000 (from cycles = 100000000, f = 0.5, dt = 0.005) is not allowed"
        in res.output
    ), res.output[-1500:]
    assert "at most 2^31 - 1 steps" in res.output and "Created orthogonal box" not in res.output


def test_integers_are_recorded_as_numbers(tmp_path):
    """A decimal integer with a sign or leading zeros is the integer it spells, in the summary
    too (a JSON number, never the text)."""
    scene.run_scene(tmp_path, **dict(SMALL, s="+10", seed="0012345", h="01")).check()
    p = scene.summary(tmp_path)["parameters"]
    assert (p["s"], p["seed"], p["h"]) == (10, 12345, 1)
    assert all(type(p[k]) is int for k in ("s", "seed", "h", "cycles", "blocks", "nlevels"))


def test_the_measurement_line_is_echoed_once(tmp_path):
    """LAMMPS echoes a command line once more for each $ substitution in it: fix strata takes
    its values from the deck variables by name."""
    scene.run_scene(tmp_path, **SMALL).check()
    log = (tmp_path / "log.lammps").read_text()
    assert sum(l.startswith("fix strata grains flow/strata") for l in log.splitlines()) == 1


def test_resume_without_restart_file_stops(tmp_path):
    res = scene.run_scene(tmp_path, **dict(SMALL, resume="yes"))
    assert res.returncode != 0 and "ERROR" in res.output
    assert "restart_file = none is not allowed (resume yes continues the run" in res.output
    assert not (tmp_path / "summary.json").exists()


def test_resume_with_other_protocol_stops(tmp_path):
    """A continued run must keep the measurement protocol (the fix checks the parameters recorded
    in its restart state, the deck's protocol among them): a longer run with blocks of another
    length is no extension of it."""
    first = tmp_path / "first"
    scene.run_scene(first, **SMALL, restarts="all").check()
    res = scene.run_scene(
        tmp_path / "second",
        **dict(SMALL, cycles=6, resume="yes", restart_file=str(first / "restart.1200")),
    )
    assert res.returncode != 0, "resumed with blocks of 2 from a restart with blocks of 1"
    assert (
        "the restart file was written with blocks of 1 cycles (cycles 4, equilibrate 2, blocks "
        "2), but the fix now has blocks of 2 (cycles 6, blocks 2); a continued run keeps the "
        "block length: cycles 6 needs blocks 4"
    ) in res.output, res.output[-1500:]
    assert not (tmp_path / "second" / "summary.json").exists()
    res = scene.run_scene(
        tmp_path / "third",
        **dict(SMALL, equilibrate=1, blocks=3, resume="yes", restart_file=first / "restart.1200"),
    )
    assert "equilibrate = 2 in the restart, 1 now" in res.output, res.output[-1500:]


@pytest.mark.parametrize(
    "name, value, reason",
    [
        ("nlevels", "-1", "the number of levels, or auto for ceil((tooth_height + 3 h + 10)/dz)"),
        ("nlevels", "2.5", "the number of levels, or auto for ceil((tooth_height + 3 h + 10)/dz)"),
        ("field_blocks", "-1", "the number of blocks of the flow field, or auto for blocks"),
        ("field_blocks", "2.5", "the number of blocks of the flow field, or auto for blocks"),
    ],
)
def test_a_number_or_auto_that_is_no_word_gets_the_named_error(tmp_path, name, value, reason):
    """A value LAMMPS's if cannot read as a word (a sign, a point) is checked as the others are,
    not stopped by the if's "Invalid Boolean syntax"."""
    res = scene.run_scene(tmp_path, **{**SMALL, name: value})
    assert res.returncode != 0
    assert "Invalid Boolean" not in res.output, res.output[-1500:]
    assert (
        f"{name} = {value} is not allowed ({reason}); it must be an integer in [1, 100000]"
        in res.output
    ), res.output[-1500:]
    assert "Created orthogonal box" not in res.output
    assert {p.name for p in tmp_path.iterdir()} <= {"log.lammps"}
