# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The deck's variables on the command line, on every engine where it applies: a name the deck
does not know stops it before any output, listing the known ones; a name given twice is warned
about and the first value is the one used; a value of the wrong type stops it, saying the type."""

import pytest

from tests.support import scene
from tests.support.scene import ENGINES, LAMMPS_ENGINES, TINY


@pytest.mark.parametrize("engine", ENGINES)
def test_unknown_variable_stops_listing_the_known_ones(engine, tmp_path):
    res = scene.run_on(engine, tmp_path, **dict(TINY, cylces=10))
    assert res.returncode != 0
    assert not (tmp_path / "summary.json").exists()
    if engine == "reference":
        assert "unknown option --cylces" in res.stderr
    else:
        error = next(l for l in res.output.splitlines() if l.startswith("ERROR"))
        assert "-var cylces" in error and " cycles " in error and " gamma_n " in error, error


@pytest.mark.parametrize("engine", LAMMPS_ENGINES)
def test_variable_given_twice_is_warned_about(engine, tmp_path):
    res = scene.run_on(engine, tmp_path, args=("-var", "s", "5"), **TINY).check()
    assert "-var s is given 2 times: LAMMPS keeps the first value (10)" in res.output
    assert scene.summary(tmp_path / "summary.json")["parameters"]["s"] == 10


def test_integer_check_says_integer(tmp_path):
    res = scene.run_on("launcher", tmp_path, **dict(TINY, s="abc"))
    assert res.returncode != 0 and "s = abc is not allowed; it must be an integer in" in res.output
    assert not (tmp_path / "summary.json").exists()
