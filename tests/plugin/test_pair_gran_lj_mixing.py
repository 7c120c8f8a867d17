# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""gran/lj type pairs left to mixing: the I J coefficients are the geometric means of I I and
J J (same forces as writing them out), and the damping-stability warning checks mixed pairs too."""

import math
import re

import numpy as np
import pytest

from analysis.lammps_files import read_dump
from tests.support.decks import FORCE_DUMP, HEADER_2D

# a type 1 grain and a type 2 grain in contact, moving towards each other and spinning
PAIR = """region box block -5 5 -5 5 -0.5 0.5
create_box 2 box
create_atoms 1 single 0 0 0
create_atoms 2 single 0.9 0.1 0
set atom 1 diameter 1.0
set atom 2 diameter 0.8
set type * density/disc 1.2732395447351628
set atom 1 vx 0.4 vy -0.2 omega 0 0 1.5
set atom 2 vx -0.3 vy 0.1 omega 0 0 -0.5
pair_style gran/lj
pair_coeff 1 1 1.0 {gn1} 4.0 0.5
pair_coeff 2 2 2.0 {gn2} 9.0 0.3
{extra}timestep 0.005
run 0
"""


def forces(lammps, tmp_path, name, extra="", gn1=2.0, gn2=8.0):
    res = lammps(
        HEADER_2D + PAIR.format(gn1=gn1, gn2=gn2, extra=extra) + FORCE_DUMP,
        name=name,
        variables={"newton": "on"},
    ).check()
    return res, read_dump(tmp_path / name / "forces.dump")


def test_mixed_pair_is_the_geometric_mean(lammps, tmp_path):
    _, mixed = forces(lammps, tmp_path, "mixed")
    explicit = (
        f"pair_coeff 1 2 {math.sqrt(2.0)!r} {math.sqrt(16.0)!r} {math.sqrt(36.0)!r} "
        f"{math.sqrt(0.15)!r}\n"
    )
    _, written = forces(lammps, tmp_path, "written", extra=explicit)
    assert np.abs(mixed["fx"]).max() > 1.0 and np.abs(mixed["tqz"]).max() > 0.01
    for k in ("fx", "fy", "tqz"):
        assert np.allclose(mixed[k], written[k], rtol=1e-14, atol=0), k


def test_damping_warning_covers_mixed_pairs(lammps, tmp_path):
    """gamma_n = 200 (I I) and 800 (J J) mix to 400; m_eff = m1 m2 / (m1 + m2) = 0.64 / 1.64
    gives gamma_n dt / m_eff = 5.125 for the 1 2 pair (1 1: 2, 2 2: 12.5)."""
    res, _ = forces(lammps, tmp_path, "warn", gn1=200.0, gn2=800.0)
    m1, m2 = 1.0, 0.64
    warned = {
        tuple(m[1:]): float(m[0])
        for m in re.findall(
            r"gamma_n dt / m_eff = ([0-9.]+) for the lightest atoms of types (\d) (\d)", res.output
        )
    }
    assert warned[("1", "2")] == pytest.approx(400.0 * 0.005 / (m1 * m2 / (m1 + m2)), rel=1e-2)
    assert warned[("1", "1")] == pytest.approx(2.0) and warned[("2", "2")] == pytest.approx(12.5)
