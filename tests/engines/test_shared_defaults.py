# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""One vocabulary (docs/glossary.md): every option of `sawtooth-ref --help` that is also a deck
variable of inputs/parameters.lmp has the same name and the same default; the options of only
one engine are listed here, each with the reason."""

import re
import subprocess

import pytest

from analysis import engines, parameters

DECK_DEFAULTS = {name: str(spec.default) for name, spec in parameters.SPECS.items()}

KERNEL_ONLY = {
    "steps": "a plain run of N steps without measuring, for the cross-checks (LAMMPS: 'run N')",
    "y_top": "the height above which a grain is lost; the deck derives its box from the scene",
    "from_data": "start from a LAMMPS data file (LAMMPS: read_data in a deck of its own)",
    "write_data": "write the final state as a LAMMPS data file (LAMMPS: write_data)",
    "dump_forces": "write forces and torques (LAMMPS: write_dump ... fx fy tqz)",
    "trajectory": "a trajectory file of the kernel's own layout (the deck: dump_every)",
    "every": "steps between trajectory frames of --trajectory",
}
DECK_ONLY = {
    "dump_every": "LAMMPS trajectory dumps (the kernel: --trajectory and --every)",
    "dump_start": "first cycle of the LAMMPS trajectory dumps",
    "restart_every": "LAMMPS restart files; the kernel does not restart",
    "resume": "continue a LAMMPS run from a restart file; the kernel does not restart",
    "restart_file": "the restart file resume reads",
    "thermo_cycles": "LAMMPS progress lines; the kernel prints none",
}


def kernel_options() -> dict:
    """name -> (default as printed, allowed) from `sawtooth-ref --help`."""
    exe = [engines.get("reference").executable()]
    text = subprocess.run(
        exe + ["--help"], capture_output=True, text=True, check=True, timeout=60
    ).stdout
    options = {
        m.group(1): (m.group(2), m.group(3))
        for m in re.finditer(r"^\s+--(\w+)\s+\[(.*?)\]\s+(.*)$", text, re.M)
    }
    assert len(options) > 20, f"no option table in sawtooth-ref --help:\n{text}"
    return options


def same_default(kernel: str, allowed: str, deck: str) -> bool:
    kernel = kernel.strip('"')
    if kernel == "null" and "or auto" in allowed:  # an unset optional value is "auto"
        kernel = "auto"
    try:
        return float(kernel) == float(deck)
    except ValueError:
        return kernel == deck


def test_every_shared_name_has_the_same_default():
    options = kernel_options()
    shared = sorted(set(options) & set(DECK_DEFAULTS))
    assert len(shared) >= 30, shared
    differ = {
        n: (options[n][0], DECK_DEFAULTS[n])
        for n in shared
        if not same_default(options[n][0], options[n][1], DECK_DEFAULTS[n])
    }
    assert not differ, f"kernel default vs deck default: {differ}"


def test_names_of_one_engine_only_are_the_listed_ones():
    options = kernel_options()
    assert set(options) - set(DECK_DEFAULTS) == set(KERNEL_ONLY)
    assert set(DECK_DEFAULTS) - set(options) == set(DECK_ONLY)


@pytest.mark.parametrize(
    "kernel, allowed, deck, same",
    [
        ("0.6", "skin > 0", "0.6", True),
        ("1", "A >= 0", "1.0", True),
        ("0.3", "skin > 0", "0.6", False),
        ('"yes"', "yes | no", "yes", True),
        ("null", "a positive integer or auto", "auto", True),
        ("null", "a file name", "auto", False),
    ],
)
def test_default_comparison_can_fail(kernel, allowed, deck, same):
    assert same_default(kernel, allowed, deck) == same
