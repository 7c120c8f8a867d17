# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""analysis/parameters.py: the deck's variables as LAMMPS itself reads them (defaults printed by
the deck, the round() of LAMMPS for N), and the parser on a deck of its own."""

import re

import pytest

from analysis import engines, parameters
from analysis.sweep import grid


def test_defaults_are_what_the_deck_uses(tmp_path):
    # the deck itself prints what it got: every default, as LAMMPS parsed inputs/parameters.lmp
    # (but those it replaces by a derived value: nlevels auto, restart_every 0, ...)
    derived = re.findall(r"variable (\w+) delete", parameters.PARAMETERS.read_text())
    names = [
        n
        for n, s in parameters.SPECS.items()
        if s.type in ("int", "real", "choice") and n not in derived
    ]
    assert "f" in names and "nlevels" in derived
    deck = (
        f"variable inputs index {engines.INPUTS}\ninclude ${{inputs}}/setup.lmp\n"
        f"include ${{inputs}}/parameters.lmp\n"
        + "".join(f'print "value {n} ${{{n}}}"\n' for n in names)
    )
    run = engines.get("launcher").run_deck(deck, tmp_path).check()
    printed = dict(l.split()[1:3] for l in run.stdout.splitlines() if l.startswith("value "))
    assert set(printed) == set(names)
    for n in names:
        d = parameters.defaults()[n]
        assert (float(printed[n]) == d) if isinstance(d, (int, float)) else printed[n] == d, n
    assert isinstance(parameters.defaults()["s"], int)
    assert isinstance(parameters.defaults()["width"], float)


@pytest.mark.parametrize(
    "f, dt", [(0.5, 0.005), (0.3, 0.005), (0.7, 0.0025), (1.0, 0.4), (0.2, 0.001), (2.0, 0.25)]
)
def test_steps_per_cycle_is_lammps_round(tmp_path, f, dt):
    # LAMMPS's own arithmetic, the expression of inputs/parameters.lmp; 1/(1.0 * 0.4) = 2.5 and
    # 1/(2 * 0.25) = 2 test the half and the exact case
    deck = f'print "N $(round(1.0/({f!r}*{dt!r})))"\n'
    out = engines.get("launcher").run_deck(deck, tmp_path).check().stdout
    n = int(float(next(l for l in out.splitlines() if l.startswith("N ")).split()[1]))
    assert parameters.steps_per_cycle(f, dt) == n
    assert parameters.dt_used(f, dt) == 1.0 / (f * n)
    assert parameters.steps_per_cycle(10.0, 1.0) == 1


def test_specs_of_a_deck(tmp_path):
    deck = tmp_path / "p.lmp"
    deck.write_text(
        "variable a index 3   # an int\nvariable b index 0.5\nvariable c index no\n"
        "variable d index auto\nvariable e index x\n"
        "check_variable a int [1,10] b real (0,1) &\n  c choice yes,no\n"
        'if "${d} != auto" then "check_variable d int [1,inf)"\n'
    )
    specs = parameters.read_specs(deck)
    assert specs["a"] == parameters.Spec("a", 3, "int", 1.0, 10.0, doc="an int", text="3")
    assert specs["b"].default == 0.5 and specs["b"].low_open and specs["b"].high_open
    assert specs["b"].describe() == "a real number in (0, 1)"
    assert specs["c"].choices == ("yes", "no") and specs["c"].describe() == "one of yes, no"
    assert specs["d"].default == "auto" and specs["d"].type == "int"
    assert specs["e"].type is None and specs["e"].describe() == "any value"


def test_the_request_for_no_restart_files_is_a_value_the_deck_takes():
    """parameters.NO_RESTARTS, once set, names a deck variable and a value its rule allows; the
    kernel, which writes no restart files, is never given it."""
    kernel = engines.get("reference")
    assert parameters.no_restarts(kernel) == {}
    if parameters.NO_RESTARTS is None:
        assert parameters.no_restarts(engines.get("launcher")) == {}
        return
    name, value = parameters.NO_RESTARTS
    assert name in parameters.SPECS, f"{name} is no variable of inputs/parameters.lmp"
    assert grid.canonical(parameters.SPECS[name], value) == value
    assert parameters.no_restarts(engines.get("launcher")) == {name: value}
