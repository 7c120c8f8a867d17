# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""fix nve/disc: the fused 2D disk integrator with gravity gives, from the same scene, the very
trajectory of the stock styles it replaces (nve/sphere disc or nve, fix gravity, fix enforce2d),
with and without rotation, on one and two ranks; and it names its bad arguments."""

import numpy as np
import pytest

from analysis.lammps_files import read_dump
from analysis.engines import DECK_HEAD

# the deck's small scene (s = 10, h = 2, width 30) with its base motion, not yet integrated
SCENE = (
    DECK_HEAD + "include ${inputs}/scene.lmp\nneighbor ${skin} bin\n"
    "neigh_modify delay 0 every 1 check yes exclude type 2 2\n"
    "fix base_motion base vibrate ${A} ${f}\n"
)
VARS = dict(s=10, h=2, width=30, cycles=1, equilibrate=0, blocks=1, out=".")
STOCK = {"sphere": "fix integrate grains nve/sphere disc\n", "point": "fix integrate grains nve\n"}
STOCK_REST = "fix gravity grains gravity ${g} vector 0 -1 0\nfix two_d all enforce2d\n"
FUSED = "fix integrate grains nve/disc gravity ${g}\n"
STATE = (
    "run 600\nwrite_dump all custom state.dump id x y vx vy omegaz fx fy tqz "
    "modify sort id format float %.17g\n"
)


@pytest.mark.parametrize("np_ranks", [1, 2])
@pytest.mark.parametrize("gamma_s, stock", [(5.0, "sphere"), (0.0, "point")])
def test_same_trajectory_as_stock_styles(lammps, tmp_path, gamma_s, stock, np_ranks):
    """600 steps (1.5 base cycles: grain-grain and grain-base impacts, rolling): positions,
    velocities, spins, forces and torques equal the stock path's bit for bit (the fused fix does
    the same floating-point operations in the same order)."""
    variables = dict(VARS, gamma_s=gamma_s)
    lammps(
        SCENE + STOCK[stock] + STOCK_REST + STATE, name="stock", ranks=np_ranks, variables=variables
    ).check()
    lammps(SCENE + FUSED + STATE, name="fused", ranks=np_ranks, variables=variables).check()
    a = read_dump(tmp_path / "stock" / "state.dump")
    b = read_dump(tmp_path / "fused" / "state.dump")
    assert np.abs(a["omegaz"]).max() > 0.1 if gamma_s > 0 else not np.any(a["omegaz"])
    for k in ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz"):
        assert np.array_equal(a[k], b[k]), k


def test_free_fall_and_spin(lammps, tmp_path):
    """One disk in free flight under g = 2.5, spinning: y(t) = y0 + v0 t - g t^2 / 2 exactly
    (velocity Verlet is exact for constant force), vx and omega constant."""
    deck = (
        "dimension 2\nunits lj\natom_style sphere\nboundary p f p\ncomm_modify vel yes\n"
        "region box block 0 10 -100 10 -0.5 0.5\ncreate_box 1 box\n"
        "create_atoms 1 single 5 0 0\nset atom 1 diameter 1 density/disc 1.2732395447351628\n"
        "velocity all set 0.3 1.5 0\nset atom 1 omega 0 0 0.7\n"
        "pair_style gran/lj\npair_coeff * * 1 5 5 0.5\ntimestep 0.01\n"
        "fix integrate all nve/disc gravity 2.5\nrun 300\n"
        "write_dump all custom state.dump id x y vx vy omegaz modify format float %.17g\n"
    )
    lammps(deck, name="fall").check()
    s = read_dump(tmp_path / "fall" / "state.dump")
    t = 3.0
    assert s["y"][0] == pytest.approx(1.5 * t - 2.5 * t * t / 2, abs=1e-10)
    assert s["vy"][0] == pytest.approx(1.5 - 2.5 * t, abs=1e-10)
    assert s["x"][0] == pytest.approx(5 + 0.3 * t, abs=1e-10)
    assert s["vx"][0] == 0.3 and s["omegaz"][0] == 0.7


@pytest.mark.parametrize(
    "args, message",
    [
        ("gravity -1", "fix nve/disc: gravity = -1"),
        ("gravity", "expected 'fix ID group nve/disc [gravity g]'"),
        ("g 5", "unknown keyword g; allowed: gravity"),
    ],
)
def test_bad_arguments(lammps, args, message):
    res = lammps(SCENE + f"fix i grains nve/disc {args}\n", name="bad", variables=VARS)
    assert res.returncode != 0
    assert message in res.output


def test_in_3d_only_a_slab(lammps):
    """In 3D the fix integrates disks in the plane z = 0 (test_fix_wall_cell.py: the slab)."""
    res = lammps(
        "units lj\natom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n"
        "create_atoms 1 single 0.5 0.5 0.5\nfix i all nve/disc\nrun 0\n",
        name="3d",
    )
    assert res.returncode != 0
    assert "fix nve/disc: in 3D it integrates a slab of disks in the plane z = 0" in res.output


def test_plugin_mode_matches_launcher(lammps, tmp_path):
    """Both new fixes load as a plugin too: the same 600 steps in the PLUGIN host and in the
    launcher give the same state bit for bit."""
    lammps(SCENE + FUSED + STATE, name="launcher", variables=VARS).check()
    res = lammps(SCENE + FUSED + STATE, name="plugin", engine="plugin", variables=VARS).check()
    assert "Loading plugin: Rigid vibration" in res.stdout
    assert "Loading plugin: Velocity Verlet for 2D disks" in res.stdout
    a = read_dump(tmp_path / "launcher" / "state.dump")
    b = read_dump(tmp_path / "plugin" / "state.dump")
    for k in ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz"):
        assert np.array_equal(a[k], b[k]), k
