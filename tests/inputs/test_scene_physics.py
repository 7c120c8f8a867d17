# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Physics smoke checks of the whole scene on small, short runs (L = 60, s = 10, h = 2: 120
grains; a few seconds each). Expectations from docs/model.md: no take-off and so no flow for
Gamma < 1; no flow on a flat or symmetric base; mirrored teeth reverse the flow."""

import math

import numpy as np
import pytest
from lammps.formats import AvgChunkFile
from scipy import stats

from tests.support import scene

SCENE = dict(s=10, h=2, width=60, strata="yes")
# 200 cycles of which 20 discarded, 10 blocks of 18 cycles (~36 tau, longer than the
# correlation time of the flow; shorter blocks of 3 cycles gave visibly correlated values)
STATS = dict(cycles=200, equilibrate=20, blocks=10)


def null_bound(blocks):
    """How many standard errors the mean of `blocks` block values of a zero flow stays within,
    but for 0.2 % of runs: Student's t with blocks - 1 degrees of freedom (4.30 for 10 blocks).
    Three errors, as these tests had, is exceeded by 1.5 % of such means, and more often when
    neighbouring blocks are correlated: of 20 runs of the paper's symmetric scene (10 seeds,
    both neighbour lists) two landed at 3.0 and 3.6 errors, none beyond."""
    return stats.t.ppf(1 - 0.001, blocks - 1)


NULL = null_bound(STATS["blocks"])


def run(tmp_path, name, **v):
    scene.run_scene(tmp_path / name, **{**SCENE, **STATS, **v}).check()
    return scene.summary(tmp_path / name)


def test_no_takeoff_no_flow_below_gamma_one(tmp_path):
    """f = 0.2: Gamma = A (2 pi f)^2/g = 0.316 < 1. The base acceleration never exceeds g, so
    the layer never leaves it: after the initial transient (unit speeds from the grid) has
    been damped, the grains rest in the valleys and ride with the base. Measured after 10
    cycles (50 tau; by then the residual flow, ~1e-4, shrinks by ~0.6 per cycle): every block
    of the flow below 1e-3 in magnitude, i.e. below 1.5% of the driven flow of this scene at
    f = 0.5 (~0.08), and decreasing; at base minima no grain above the height of a compact
    layer, H + h dmax = 4 (level 3 of dz = 1.2), whereas at f = 0.5 the layer reaches level 7
    and higher."""
    summ = run(tmp_path, "low", f=0.2, cycles=20, equilibrate=10, blocks=5)
    assert summ["steps_per_cycle"] == 1000
    gamma = (2 * math.pi * 0.2) ** 2 / 5
    assert gamma < 1
    blocks = summ["overall"]["block_values"]
    assert max(abs(b) for b in blocks) < 1e-3, blocks
    assert abs(blocks[-1]) < abs(blocks[0]), f"the flow does not die out: {blocks}"
    top = max(l["level"] for l in summ["levels"] if l["count"] > 0)
    assert top <= math.floor((2.0 + 2 * 1.0) / 1.2), f"grains at level {top} for Gamma < 1"
    assert summ["above_fraction"] == 0


def test_flat_base_gives_no_flow(tmp_path):
    summ = run(tmp_path, "flat", base="flat")
    o = summ["overall"]
    assert o["err"] > 0
    assert abs(o["v"]) < NULL * o["err"], f"flat base: flow {o['v']:.4f} +- {o['err']:.4f}"


def test_symmetric_teeth_give_no_flow(tmp_path):
    summ = run(tmp_path, "symmetric", base="symmetric")
    o = summ["overall"]
    assert o["err"] > 0
    assert abs(o["v"]) < NULL * o["err"], f"symmetric base: flow {o['v']:.4f} +- {o['err']:.4f}"


def test_mirrored_teeth_reverse_the_flow(tmp_path):
    """Both flows significant (> 3 errors), of opposite sign, and equal and opposite within
    3 combined errors. The layer takes off: levels well above the compact layer occupied."""
    a = run(tmp_path, "plain", strata="yes")
    b = run(tmp_path, "mirror", mirror="yes")
    va, ea = a["overall"]["v"], a["overall"]["err"]
    vb, eb = b["overall"]["v"], b["overall"]["err"]
    assert abs(va) > 3 * ea, f"no significant flow on the sawtooth: {va:.4f} +- {ea:.4f}"
    assert abs(vb) > 3 * eb, f"no significant flow on the mirror: {vb:.4f} +- {eb:.4f}"
    assert va * vb < 0
    assert abs(va + vb) < NULL * math.hypot(ea, eb), (va, ea, vb, eb)
    top = max(l["level"] for l in a["levels"] if l["count"] > 0)
    assert top >= 5
    # the count-weighted mean of the level velocities is the overall flow (docs/model.md: the
    # paper's density-weighted mean), block by block, when no grain is above the levels
    for name, summ in (("plain", a), ("mirror", b)):
        assert summ["above_fraction"] == 0
        f = AvgChunkFile(str(tmp_path / name / "strata.dat"))
        n = np.array([c["ncount"] for c in f.chunks])
        v = np.array([c["vx"] for c in f.chunks])
        weighted = (n * v).sum(axis=0) / n.sum(axis=0)
        # the file's counts carry 10 significant digits: a block value near 0 is known to about
        # 1e-10 of the largest level velocity, not to 1e-9 of itself
        tol = 1e-9 * np.abs(v).max()
        assert np.allclose(weighted, summ["overall"]["block_values"], rtol=1e-9, atol=tol)


@pytest.mark.long
@pytest.mark.parametrize("kind", ["flat", "symmetric"])
def test_no_flow_paper_scene(tmp_path, kind):
    """The paper's layer, L = 90, h = 4, s = 20 (360 grains), 500 cycles."""
    v = dict(s=20, h=4, width=90, cycles=500, equilibrate=100, blocks=10, base=kind)
    scene.run_scene(tmp_path, **v).check()
    o = scene.summary(tmp_path)["overall"]
    bound = null_bound(v["blocks"])
    assert abs(o["v"]) < bound * o["err"], f"{kind} base: flow {o['v']:.4f} +- {o['err']:.4f}"


@pytest.mark.long
def test_mirror_reverses_flow_paper_scene(tmp_path):
    """L = 90, h = 4, s = 10, f = 0.5, 500 cycles: the flow (negative at low s in the paper,
    Fig. 2) and its mirror image."""
    v = dict(s=10, h=4, width=90, cycles=500, equilibrate=100, blocks=10)
    scene.run_scene(tmp_path / "plain", **v).check()
    scene.run_scene(tmp_path / "mirror", mirror="yes", **v).check()
    a = scene.summary(tmp_path / "plain")["overall"]
    b = scene.summary(tmp_path / "mirror")["overall"]
    assert a["v"] < -3 * a["err"] and b["v"] > 3 * b["err"]
    assert abs(a["v"] + b["v"]) < null_bound(v["blocks"]) * math.hypot(a["err"], b["err"])
