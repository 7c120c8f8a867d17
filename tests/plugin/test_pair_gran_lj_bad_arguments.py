# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Every bad gran/lj argument or set-up stops LAMMPS with an ERROR that names the argument (and
the allowed range), with a non-zero exit."""

import pytest

from tests.support import hosts
from tests.support.decks import LOAD_STYLES

GOOD = {
    "dimension": "dimension 2",
    "atom_style": "atom_style sphere",
    "comm": "comm_modify vel yes",
    "diameter": "set type 1 diameter 1.0",
    "pair_style": "pair_style gran/lj",
    "pair_coeff": "pair_coeff * * 1 5 5 0.5",
    "spacing": "1.0",
}


def deck(**change):
    p = {**GOOD, **change}
    return (
        LOAD_STYLES
        + f"""{p['dimension']}
units lj
{p['atom_style']}
boundary p p p
{p['comm']}
region box block 0 10 0 10 -0.5 0.5
create_box 2 box
create_atoms 1 single 2 5 0
create_atoms 1 single $(2+{p['spacing']}) 5 0
{p['diameter']}
{p['pair_style']}
{p['pair_coeff']}
run 0
"""
    )


CASES = [
    ("unknown_keyword", dict(pair_style="pair_style gran/lj spin 1"), "unknown keyword spin"),
    (
        "keyword_without_value",
        dict(pair_style="pair_style gran/lj arms"),
        "keyword arms needs a value",
    ),
    ("bad_arms", dict(pair_style="pair_style gran/lj arms sideways"), "arms = sideways"),
    (
        "overlap_limit_range",
        dict(pair_style="pair_style gran/lj overlap_limit 1.5"),
        "overlap_limit = 1.5 is not allowed; it must be a finite number in [0, 1)",
    ),
    ("too_few", dict(pair_coeff="pair_coeff * * 1 5 5"), "(6 or 7 arguments), got 5"),
    ("too_many", dict(pair_coeff="pair_coeff * * 1 5 5 0.5 2 3"), "(6 or 7 arguments), got 8"),
    ("non_numeric_eps", dict(pair_coeff="pair_coeff * * abc 5 5 0.5"), "eps = abc is not allowed"),
    (
        "negative_eps",
        dict(pair_coeff="pair_coeff * * -1 5 5 0.5"),
        "eps = -1 is not allowed; it must be a finite number in (0, inf)",
    ),
    (
        "negative_gamma_n",
        dict(pair_coeff="pair_coeff * * 1 -5 5 0.5"),
        "gamma_n = -5 is not allowed; it must be a finite number in [0, inf)",
    ),
    ("nan_gamma_s", dict(pair_coeff="pair_coeff * * 1 5 nan 0.5"), "gamma_s = nan is not allowed"),
    ("inf_mu", dict(pair_coeff="pair_coeff * * 1 5 5 inf"), "mu = inf is not allowed"),
    (
        "type_I_out_of_range",
        dict(pair_coeff="pair_coeff 3 1 1 5 5 0.5"),
        "atom type I = 3 is not allowed; it must be an integer in [1, 2]",
    ),
    (
        "type_J_out_of_range",
        dict(pair_coeff="pair_coeff 1 0 1 5 5 0.5"),
        "atom type J = 0 is not allowed",
    ),
    (
        "negative_cutoff",
        dict(pair_coeff="pair_coeff * * 1 5 5 0.5 -1"),
        "cutoff = -1 is not allowed",
    ),
    (
        "cutoff_too_small",
        dict(pair_coeff="pair_coeff * * 1 5 5 0.5 0.9"),
        "is smaller than 2^(1/6)",
    ),
    (
        "three_d_neigh_own",
        dict(dimension="dimension 3", pair_style="pair_style gran/lj neigh own"),
        "neigh own is not possible with dimension 3",
    ),
    (
        "three_d_not_sphere",
        dict(dimension="dimension 3", atom_style="atom_style atomic", diameter=""),
        "(dimension 3: omega and torque as 3-vectors): use 'atom_style sphere'",
    ),
    ("no_ghost_velocity", dict(comm="comm_modify vel no"), "add 'comm_modify vel yes'"),
    ("not_sphere", dict(atom_style="atom_style atomic", diameter=""), "use 'atom_style sphere'"),
    ("zero_diameter", dict(diameter="set atom 1 diameter 0.0"), "1 atoms have a diameter <= 0"),
    ("overlap", dict(spacing="0.5"), "closer than overlap_limit 0.7 sigma_ij"),
]


@pytest.mark.parametrize("name,change,message", CASES, ids=[c[0] for c in CASES])
def test_bad_input_stops_with_named_error(lammps, name, change, message):
    res = lammps(deck(**change), name=name)
    assert res.returncode != 0, f"{name}: exit code 0"
    assert "ERROR" in res.output, res.output[-2000:]
    assert message in res.output, res.output[-2000:]


def test_good_deck_runs(lammps):
    assert lammps(deck()).returncode == 0


def test_good_3d_deck_runs_on_lammps_list(lammps):
    res = lammps(deck(dimension="dimension 3"), name="three_d")
    assert res.returncode == 0, res.output[-1500:]
    assert "spheres in 3D" in res.output
    assert "neighbour list: LAMMPS's (dimension 3" in res.output


@pytest.mark.parametrize("engine", hosts.PLUGIN_MODES)
@pytest.mark.parametrize(
    "name,change,message",
    [c for c in CASES if c[0] in ("negative_eps", "no_ghost_velocity", "three_d_neigh_own")],
    ids=["eps", "three_d", "ghost"],
)
def test_bad_input_in_plugin_mode(lammps, name, change, message, engine):
    res = lammps(deck(**change), name=name, engine=engine)
    assert res.returncode != 0 and message in res.output


def test_unstable_damping_is_warned(lammps):
    """gamma_n dt / m_eff = 500 x 0.005 / 0.5 = 5 for two free unit grains: past the explicit
    damping limit 2; the paper's gamma_n = 5 (ratio 0.05) gives no warning."""
    density = "set type 1 density/disc 1.2732395447\n"
    bad = lammps(
        deck(
            pair_coeff="pair_coeff * * 1 500 5 0.5", diameter="set type 1 diameter 1.0\n" + density
        ),
        name="bad",
    )
    good = lammps(deck(diameter="set type 1 diameter 1.0\n" + density), name="good")
    assert (
        "WARNING: Pair gran/lj: gamma_n dt / m_eff = 5 for the lightest atoms of types 1 1"
        in bad.output
    ), bad.output[-1500:]
    assert bad.returncode == 0  # a warning: the run goes on
    assert good.returncode == 0 and "gamma_n dt / m_eff" not in good.output
