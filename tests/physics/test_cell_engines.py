# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The quasi-2D cell on both engines: LAMMPS (the deck, fix wall/cell, fix base/contact's rods)
and the kernel (its own 3D scene, sharing no code with plugin/) run the same cell points to an
honest error (replicas, docs/errors.md), and their flows agree within 2.58 combined errors
(two-sided 99 %; the engines' seeds are independent draws of the packing). Three points of the
study of docs/cell.md: a rough-walled cell of gap 2, a frictionless cell of gap 1.05 and a cell
periodic in depth; `long` (minutes). By default, both engines build those cells alike: the same
grains at the same depths."""

import math

import pytest

from analysis import api, engines

TARGET = 0.005
POINTS = {
    "walls-gap2-rough": dict(s=10, cell="walls", gap=2, mu_w=0.5),
    "walls-gap1.05-frictionless": dict(s=30, cell="walls", gap=1.05, mu_w=0, gamma_s_w=0),
    "periodic-gap4": dict(s=10, cell="periodic", gap=4),
}


def both_engines():
    for engine in ("reference", "launcher"):
        if engines.get(engine).missing():
            pytest.skip(engines.get(engine).missing())


@pytest.mark.parametrize("name", sorted(POINTS))
def test_both_engines_build_the_cell_alike(tmp_path, name):
    """A few cycles of each cell on a narrow base: both engines end finished, with the same
    number of grains (h rows x floor(width) columns x max(1, floor(gap)) depths) and the grid's
    depths inside the cell."""
    both_engines()
    values = dict(POINTS[name], h=2, f=0.5, width=20, dimension=3, strata="no")
    values.update(cycles=4, equilibrate=2, blocks=1)
    depths = max(1, math.floor(values["gap"]))
    for engine in ("reference", "launcher"):
        summary = engines.get(engine).run_scene(values, tmp_path / engine).check().summary()
        assert summary.grains == 2 * 20 * depths, (engine, summary.grains)
        assert int(summary.data["parameters"]["dimension"]) == 3


@pytest.mark.long
@pytest.mark.parametrize("name", sorted(POINTS))
def test_the_engines_agree_on_the_cell(tmp_path, name):
    both_engines()
    values = dict(POINTS[name], h=4, f=0.5, dimension=3, strata="no")
    kernel = api.point(tmp_path / "kernel", engine="reference", target_error=TARGET, **values)
    lammps = api.point(tmp_path / "lammps", engine="launcher", target_error=TARGET, **values)
    z = (kernel["flow"] - lammps["flow"]) / math.hypot(kernel["err"], lammps["err"])
    print(
        f"{name}: kernel {kernel['flow']:+.5f} +- {kernel['err']:.5f} ({kernel['replicas']} "
        f"replicas, {kernel['cycles_used']} cycles), LAMMPS {lammps['flow']:+.5f} +- "
        f"{lammps['err']:.5f} ({lammps['replicas']} replicas, {lammps['cycles_used']} cycles): "
        f"z = {z:+.2f}"
    )
    for rec in (kernel, lammps):
        assert rec["stopped_by"] == "target" and rec["err"] <= TARGET, rec
    assert abs(z) <= 2.576, (name, kernel["flow"], lammps["flow"], z)


@pytest.mark.long
@pytest.mark.parametrize("engine", ["reference", "launcher"])
def test_the_slabs_flow_is_the_2d_scenes(tmp_path, engine):
    """The z-locked slab (spheres at one depth, disk mass and inertia, moving in the plane) and
    the 2D scene, each to an honest error on the same engine (h = 4, f = 0.5, s = 10, the
    figures' target): their flows agree within 2.58 combined errors. Their trajectories part
    after a few tau (the dynamics is chaotic: the slab sums the same forces in another order),
    so this is the statistical half of the 2D limit; the trajectory half is
    tests/inputs/test_cell_deck.py and tests/reference/test_cell.py."""
    if engines.get(engine).missing():
        pytest.skip(engines.get(engine).missing())
    values = dict(h=4, f=0.5, s=10, strata="no")
    plane = api.point(tmp_path / "2d", engine=engine, target_error=0.0065, **values)
    slab = api.point(
        tmp_path / "slab", engine=engine, target_error=0.0065, dimension=3, cell="slab", **values
    )
    z = (slab["flow"] - plane["flow"]) / math.hypot(slab["err"], plane["err"])
    print(
        f"{engine}: 2D {plane['flow']:+.5f} +- {plane['err']:.5f}, slab {slab['flow']:+.5f} +- "
        f"{slab['err']:.5f}: z = {z:+.2f}"
    )
    assert abs(z) <= 2.576, (engine, plane["flow"], slab["flow"], z)
