# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The grains as the deck creates them: h rows x floor(L) columns with unit spacing, the first
row just above the tooth peaks, diameters uniform in [dmin, dmax], unit speeds in uniformly
random directions, no spin, the same state on 1 and 2 ranks; mass d^2 and moment of inertia
m d^2/8 as the integrator actually uses them (measured from the velocity-Verlet updates)."""

import math

import numpy as np
import pytest
from scipy import stats

from analysis.lammps_files import read_dump
from tests.support import scene

H_TOOTH, BASE_D = 2.0, 0.33


def grains_after_setup(cwd, np_=1, **variables):
    res = scene.run_scene(
        cwd, scene.deck_text(scene.STATE_DUMP, stop=True), np=np_, **variables
    ).check()
    state = read_dump(cwd / "state.dump")
    return res, {k: v[state["type"] == 1] for k, v in state.items()}


@pytest.fixture(scope="module")
def default_grains(tmp_path_factory):
    """The default scene (L = 90, s = 20) with h = 4: 360 grains."""
    return grains_after_setup(tmp_path_factory.mktemp("grains"), h=4)[1]


def test_grid(default_grains):
    g = default_grains
    assert len(g["x"]) == 4 * 90
    cols = np.round(g["x"] - 0.5)
    assert np.abs(g["x"] - 0.5 - cols).max() < 1e-12
    assert np.array_equal(np.unique(cols), np.arange(90))
    y_rows = np.unique(np.round(g["y"], 9))
    assert len(y_rows) == 4 and np.allclose(np.diff(y_rows), 1.0, rtol=0, atol=1e-12)
    # each (column, row) once
    rows = np.round(g["y"] - y_rows[0]).astype(int)
    assert len(set(zip(cols.astype(int), rows))) == 360
    # first row just above the peaks: even a grain of the largest diameter (1.0) clears the
    # peak disk, by less than 0.1
    clearance = y_rows[0] - H_TOOTH - 0.5 * (1.0 + BASE_D)
    assert 0 < clearance < 0.1, clearance
    # and no grain touches the base anywhere: the peak is the highest point of the profile
    assert np.all(g["y"] - H_TOOTH - 0.5 * (2 * g["radius"] + BASE_D) > 0)


def test_diameters_uniform(default_grains):
    d = 2 * default_grains["radius"]
    assert d.min() >= 0.9 and d.max() <= 1.0
    ks = stats.kstest((d - 0.9) / 0.1, "uniform")
    assert ks.pvalue > 1e-3, f"diameters not uniform in [0.9, 1]: KS p = {ks.pvalue:.2g}"
    assert d.std() > 0.02  # not all equal (uniform: 0.1/sqrt(12) = 0.029)


def test_unit_speeds_random_directions_no_spin(default_grains):
    g = default_grains
    assert np.abs(np.hypot(g["vx"], g["vy"]) - 1.0).max() < 1e-12
    assert not np.any(g["omegaz"])
    angle = np.arctan2(g["vy"], g["vx"])
    ks = stats.kstest((angle + np.pi) / (2 * np.pi), "uniform")
    assert ks.pvalue > 1e-3, f"directions not uniform: KS p = {ks.pvalue:.2g}"
    # diameter and direction come from independent draws
    r = np.corrcoef(g["radius"], angle)[0, 1]
    assert abs(r) < 4 / math.sqrt(len(angle)), r


def test_mass_is_d_squared(default_grains):
    g = default_grains
    assert np.allclose(g["mass"], (2 * g["radius"]) ** 2, rtol=1e-13, atol=0)


def test_overrides_of_grid_and_diameters(tmp_path):
    """h = 3, L = 30.5 (floor: 30 columns), dmin = 0.5, another seed."""
    _, g = grains_after_setup(tmp_path, h=3, width=30.5, dmin=0.5, seed=777, s=10)
    assert len(g["x"]) == 3 * 30
    assert g["x"].max() == pytest.approx(29.5, abs=1e-12)
    d = 2 * g["radius"]
    assert d.min() >= 0.5 and d.max() <= 1.0 and d.min() < 0.6 and d.max() > 0.9


def test_seed_changes_state(tmp_path, default_grains):
    _, g = grains_after_setup(tmp_path, h=4, seed=4242)
    assert np.array_equal(g["x"], default_grains["x"])
    assert not np.allclose(g["radius"], default_grains["radius"])
    assert not np.allclose(g["vx"], default_grains["vx"])


def by_position(g):
    order = np.lexsort((np.round(g["x"], 6), np.round(g["y"], 6)))
    return {k: v[order] for k, v in g.items()}


def test_same_initial_state_on_one_and_two_ranks(tmp_path):
    """'loop geom': the random state depends on the position only (to round-off: the global
    rescaling of the Gaussian draws sums in another order on 2 ranks, which moves the last bit).
    Atom ids may be assigned differently on 2 ranks, so grains are matched by position."""
    one = by_position(grains_after_setup(tmp_path / "np1", h=4, width=60, s=10)[1])
    res, two = grains_after_setup(tmp_path / "np2", np_=2, h=4, width=60, s=10)
    assert "2 by 1 by 1 MPI processor grid" in res.stdout or "1 by 2 by 1" in res.stdout
    two = by_position(two)
    for k in ("x", "y", "radius", "mass", "vx", "vy", "omegaz"):
        assert np.abs(one[k] - two[k]).max() <= 1e-14, k


@pytest.mark.parametrize("dmin,dmax", [(0.9, 1.0), (1.0, 1.0), (0.9, 1.2)])
def test_initial_grid_has_no_overlaps(tmp_path, dmin, dmax):
    """The unit-spaced grid must not start with overlapping grains for any diameters the deck
    accepts: either the deck rejects the value, naming it, or the grains are apart."""
    res = scene.run_scene(
        tmp_path,
        scene.deck_text(scene.STATE_DUMP, stop=True),
        h=3,
        width=30,
        s=10,
        dmin=dmin,
        dmax=dmax,
    )
    if res.returncode != 0:
        assert "dmax" in res.output, res.output[-1500:]
        return
    state = read_dump(tmp_path / "state.dump")
    g = state["type"] == 1
    x, y, r = state["x"][g], state["y"][g], state["radius"][g]
    dx = scene.periodic_dx(x[:, None], x[None], 30.0)
    dist = np.hypot(dx, y[:, None] - y[None])
    np.fill_diagonal(dist, np.inf)
    overlap = (r[:, None] + r[None]) - dist
    assert overlap.max() <= 0, (
        f"dmax = {dmax} is accepted but neighbouring grains start "
        f"overlapping by {overlap.max():.3f}"
    )


def test_mass_and_inertia_used_by_the_integrator(short_run):
    """Velocity Verlet: v_{n+1} - v_n = dt (f_n + f_{n+1}) / (2 m) and the same for omega with
    the torque and I. From a per-step full-precision dump of the deck's own run, the mass and
    moment of inertia the integrator used are m = d^2 and I = m d^2/8 (uniform disk; 'fix
    nve/sphere' without 'disc' would give m d^2/10)."""
    _, g = short_run.grains
    dt = 1.0 / (0.5 * short_run.N)
    d = 2 * g["radius"][0]
    assert np.allclose(g["mass"][0], d * d, rtol=1e-13, atol=0)
    n = slice(0, 800)
    nxt = slice(1, 801)
    dv = g["vx"][nxt] - g["vx"][n]
    fsum = g["fx"][n] + g["fx"][nxt]
    ok = np.abs(dv) > 1e-3
    assert ok.sum() > 100
    m_est = dt * fsum[ok] / (2 * dv[ok])
    m = np.broadcast_to(d * d, dv.shape)[ok]
    assert np.abs(m_est / m - 1).max() < 1e-8
    dw = g["omegaz"][nxt] - g["omegaz"][n]
    tsum = g["tqz"][n] + g["tqz"][nxt]
    ok = np.abs(dw) > 1e-3
    assert ok.sum() > 100, "too few spin changes to measure the inertia"
    i_est = dt * tsum[ok] / (2 * dw[ok])
    inertia = np.broadcast_to(d**4 / 8, dw.shape)[ok]
    assert np.abs(i_est / inertia - 1).max() < 1e-8
