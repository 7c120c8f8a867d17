# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""fix wall/cell's and the slab's refusals: bad arguments and walls outside the box stop with an
ERROR naming the value; a wall contact that breaks pair gran/lj's limits, or a grain through a
wall, stops the run loudly; fix nve/disc in 3D refuses a grain out of the plane z = 0 (the
forces themselves: test_cell_contacts.py)."""

import pytest

from tests.support.decks import header

# one grain of diameter 1 near the lower wall of a box [-2, 2] in z, a base disk far away
SCENE = (
    "atom_modify map array\nregion box block 0 10 0 10 -2 2\ncreate_box 2 box\n"
    "create_atoms 1 single 5 5 {z}\ncreate_atoms 2 single 2 8 0\n"
    "set type 1 diameter 1.0\nset type 2 diameter 0.33\n"
    "pair_style gran/lj\npair_coeff * * 1.0 5.0 5.0 0.5\npair_coeff 1 2 1.0 5.0 5.0 0.5 0\n"
    "group grains type 1\ngroup base type 2\nfix base_motion base vibrate 1.0 0.5\n"
    "velocity grains set 0.0 0.0 {vz}\nfix move grains nve/sphere\n"
)
WALLS = "fix walls grains wall/cell {args}\n"
GOOD = "zlo -1.5 zhi 1.5 mu_w 0.3 gamma_s_w 2.0 vibrate base_motion"


def deck(args=GOOD, z=-1.0, vz=0.0, boundary="p f f", dimension=3, steps=0):
    return (
        header(boundary=boundary, dimension=dimension)
        + SCENE.format(z=z, vz=vz)
        + WALLS.format(args=args)
        + f"timestep 0.005\nrun {steps}\n"
    )


@pytest.mark.parametrize(
    "args, message",
    [
        (
            "zlo 1.5 zhi -1.5 mu_w 0.3 gamma_s_w 2.0 vibrate base_motion",
            "zlo = 1.5 is not below zhi = -1.5",
        ),
        (
            "zlo -2.5 zhi 1.5 mu_w 0.3 gamma_s_w 2.0 vibrate base_motion",
            "zlo = -2.5 is outside the box, whose z range is [-2, 2]",
        ),
        (
            "zlo -1.5 zhi 2.01 mu_w 0.3 gamma_s_w 2.0 vibrate base_motion",
            "zhi = 2.01 is outside the box, whose z range is [-2, 2]",
        ),
        ("zlo -1.5 zhi 1.5 mu_w -0.3 gamma_s_w 2.0 vibrate base_motion", "mu_w = -0.3"),
        ("zlo -1.5 zhi 1.5 mu_w 0.3 gamma_s_w 2.0 vibrate nothing", "nothing is not the ID"),
        ("zlo -1.5 zhi 1.5 mu_w 0.3 gamma_s_w 2.0 vibrat base_motion", "unknown keyword vibrat"),
        ("zlo -1.5 zhi 1.5 mu_w 0.3 vibrate base_motion", "expected 'fix ID group wall/cell"),
    ],
    ids=["order", "below_box", "above_box", "mu_w", "vibrate_id", "keyword", "missing"],
)
def test_bad_arguments_stop_with_the_value(lammps, args, message):
    res = lammps(deck(args), variables={"newton": "on"})
    assert res.returncode != 0 and "ERROR" in res.output
    assert message in res.output, res.output[-1500:]


def test_refuses_a_2d_simulation(lammps):
    text = deck(z=0.0, boundary="p f p", dimension=2).replace("-2 2\n", "-0.5 0.5\n")
    res = lammps(text, variables={"newton": "on"})
    assert res.returncode != 0
    assert "this simulation has dimension 2: use 'dimension 3'" in res.output, res.output[-1500:]


def test_refuses_a_box_periodic_in_z(lammps):
    res = lammps(deck(boundary="p f p"), variables={"newton": "on"})
    assert res.returncode != 0 and "the box is periodic in z" in res.output, res.output[-1500:]


def test_a_fast_impact_on_a_wall_stops_the_run(lammps):
    # at 20 sigma/tau one step moves it by 0.1 = 0.2 sigma_iw, beyond step_limit 0.15
    res = lammps(deck(z=-0.96, vz=-20.0, steps=10), variables={"newton": "on"})
    assert res.returncode != 0
    assert "[step_limit] fix wall/cell: atom 1 at z = " in res.output, res.output[-1500:]


def test_a_grain_through_a_wall_stops_the_run(lammps):
    res = lammps(
        deck(z=-1.9, steps=0).replace(
            "pair_style gran/lj\n", "pair_style gran/lj overlap_limit 0\n"
        ),
        variables={"newton": "on"},
    )
    assert res.returncode != 0
    assert "[lost_grains] fix wall/cell: atom 1 at z = -1.9 and the wall at z = -1.5" in res.output


def test_the_walls_hold_a_grain_thrown_at_them(lammps):
    """A grain at 3 sigma/tau across the gap bounces between the walls and stays between them."""
    text = deck(z=0.0, vz=3.0, steps=2000).replace(
        "run 2000\n",
        'run 2000\nprint "FINAL z = $(z[1]:%.6f) vz = $(vz[1]:%.6f)"\n',
    )
    res = lammps(text, variables={"newton": "on"}).check()
    final = res.output.split("FINAL z = ")[1].split()
    assert -1.5 < float(final[0]) < 1.5
    assert abs(float(final[3])) < 3.0  # every impact dissipates


# -- fix nve/disc's slab ----------------------------------------------------------------------

SLAB = (
    "atom_modify map array\nregion box block 0 10 0 10 -0.5 0.5\ncreate_box 1 box\ncreate_atoms 1 single 5 5 {z}\n"
    "set type 1 diameter 1.0\nset type 1 mass 1.0\npair_style gran/lj\n"
    "pair_coeff * * 1.0 5.0 5.0 0.5\nvelocity all set 0.5 0.0 {vz}\nset atom 1 omega {wx} 0 0\n"
    "fix move all nve/disc gravity 5\nrun 10\n"
)


@pytest.mark.parametrize(
    "values, message",
    [
        (dict(z=0.25, vz=0.0, wx=0.0), "atom 1 has z = 0.25, not 0"),
        (dict(z=0.0, vz=0.1, wx=0.0), "atom 1 has v_z = 0.1, not 0"),
        (dict(z=0.0, vz=0.0, wx=2.0), "atom 1 has omega_x = 2, not 0"),
    ],
    ids=["z", "v_z", "omega_x"],
)
def test_the_slab_refuses_grains_out_of_the_plane(lammps, values, message):
    res = lammps(
        header(boundary="p f f", dimension=3) + SLAB.format(**values), variables={"newton": "on"}
    )
    assert res.returncode != 0
    assert "fix nve/disc: in 3D it integrates a slab of disks in the plane z = 0" in res.output
    assert message in res.output, res.output[-1500:]


def test_the_slab_moves_in_the_plane(lammps):
    res = lammps(
        header(boundary="p f f", dimension=3)
        + SLAB.format(z=0.0, vz=0.0, wx=0.0)
        + 'print "FINAL $(x[1]:%.12f) $(y[1]:%.12f) $(z[1]) $(vz[1])"\n',
        variables={"newton": "on"},
    ).check()
    x, y, z, vz = (float(w) for w in res.output.split("FINAL ")[-1].split()[:4])
    # 10 steps of dt = 0.005 (LAMMPS's default in lj units) at 0.5 along x, falling under g = 5
    assert x == pytest.approx(5 + 0.5 * 0.05, rel=1e-12)
    assert y == pytest.approx(5 - 0.5 * 5 * 0.05**2, rel=1e-12)
    assert z == 0.0 and vz == 0.0
