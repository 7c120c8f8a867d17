# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The contact physics of analysis/contact_physics.py against independent expectations: finite
differences of the pair energy, the exact stability of velocity Verlet's linear map, energy
conservation without damping, the overdamped limit, and the modes of a ring of grains."""

import math

import numpy as np
import pytest

from analysis import contact_physics as physics

SIGMA = 0.95


@pytest.mark.parametrize("r", [0.8 * SIGMA, 0.95 * SIGMA, SIGMA, 1.05 * SIGMA])
def test_force_and_stiffness_are_derivatives_of_the_energy(r):
    h = 1e-6
    force = -(physics.lj_energy(r + h, SIGMA) - physics.lj_energy(r - h, SIGMA)) / (2 * h)
    stiffness = -(physics.lj_force(r + h, SIGMA) - physics.lj_force(r - h, SIGMA)) / (2 * h)
    assert physics.lj_force(r, SIGMA) == pytest.approx(force, rel=1e-7)
    assert physics.lj_curvature(r, SIGMA) == pytest.approx(stiffness, rel=1e-6)


def test_energy_and_force_vanish_at_the_cutoff():
    rc = physics.CUT * SIGMA
    assert abs(physics.lj_energy(rc, SIGMA)) < 1e-12
    assert abs(physics.lj_force(rc, SIGMA)) < 1e-12
    assert physics.lj_curvature(SIGMA, SIGMA) == pytest.approx(456.0 / SIGMA**2)


def verlet_map_radius(k, gamma, m, dt):
    """Spectral radius of one velocity-Verlet step of m x'' = -k x - gamma v, the damping taken
    at the half-step velocity (fix nve/sphere with gran/lj): the linear map of the state
    (x, v, f), built by stepping the unit states."""

    def step(x, v, f):
        v_half = v + 0.5 * dt * f / m
        x = x + dt * v_half
        f = -k * x - gamma * v_half
        return x, v_half + 0.5 * dt * f / m, f

    cols = [step(*unit) for unit in np.eye(3)]
    return max(abs(np.linalg.eigvals(np.array(cols).T)))


@pytest.mark.parametrize("k, gamma", [(0.0, 5.0), (456.0, 0.0), (456.0, 50.0), (100.0, 500.0)])
def test_linear_limit_is_where_the_verlet_map_turns_unstable(k, gamma):
    m = 0.45
    dt = physics.linear_limit(gamma / m, k / m)
    if gamma == 0.0:
        assert dt == pytest.approx(2.0 / math.sqrt(k / m))  # omega dt < 2
    if k == 0.0:
        assert dt == pytest.approx(2.0 * m / gamma)  # gamma dt / m < 2
    assert verlet_map_radius(k, gamma, m, 0.99 * dt) <= 1.0 + 1e-12
    assert verlet_map_radius(k, gamma, m, 1.01 * dt) > 1.0


def test_two_body_limit_lies_below_the_bare_damping_bound():
    m_eff, sigma, gamma_n = 0.4475, 0.95, 50.0
    stiff = physics.two_body_limit(m_eff, sigma, gamma_n)
    assert stiff < 2.0 * m_eff / gamma_n
    a, b = gamma_n * stiff / m_eff, 456.0 / sigma**2 * stiff**2 / m_eff
    assert b + 2.0 * a == pytest.approx(4.0)


def test_undamped_collision_returns_all_its_energy():
    e, t = physics.restitution(2.0, SIGMA, 0.45, gamma_n=0.0)
    assert e == pytest.approx(1.0, abs=1e-9) and t > 0.0


def test_verlet_restitution_converges_to_the_ode():
    e_ode, _ = physics.restitution(2.0, SIGMA, 0.45)
    errs = [
        abs(physics.verlet_restitution(2.0, SIGMA, 0.45, dt, gap=0.0) - e_ode)
        for dt in (0.004, 0.001)
    ]
    assert errs[1] < errs[0] / 2.5, errs  # first order in dt


def test_creep_is_overdamped_at_large_damping():
    """m r'' small against gamma_n r': the opening speed is F_LJ(r) / gamma_n."""
    gamma_n, m_eff = 500.0, 0.45
    r, u = physics.creep_ode(SIGMA, SIGMA, m_eff, gamma_n, 2.0)
    assert SIGMA < r < physics.CUT * SIGMA
    assert u == pytest.approx(physics.lj_force(r, SIGMA) / gamma_n, rel=1e-2)


def ring(n=8, d=1.0):
    """n equal grains touching in a periodic row (width n d)."""
    return {
        "type": np.ones(n),
        "radius": np.full(n, 0.5 * d),
        "x": d * (np.arange(n) + 0.5),
        "y": np.zeros(n),
        "vx": np.zeros(n),
        "vy": np.zeros(n),
        "omegaz": np.zeros(n),
    }, n * d


def test_ring_modes():
    """The alternating mode of a ring of grains of mass m: lambda_D = 4 gamma_n / m, and
    lambda_K = 4 U''(sigma) / m."""
    frame, width = ring()
    lam_d, lam_k = physics.network_rates(frame, width, gamma_n=5.0)
    assert lam_d == pytest.approx(4.0 * 5.0)
    assert lam_k == pytest.approx(4.0 * 456.0)


def test_energy_of_a_configuration():
    """Two grains d = 1 (m = 1, I = 1/8) apart: kinetic and potential energy in gravity only;
    then in contact at r = 0.9: plus the pair energy."""
    frame, _ = ring(n=2)
    frame["x"], frame["y"] = np.array([0.0, 5.0]), np.array([0.0, 2.0])
    frame["vx"][0], frame["omegaz"][1] = 3.0, 4.0
    e, ke = physics.total_energy(frame, 10.0, g=5.0)
    assert ke == pytest.approx(0.5 * 9.0 + 0.5 / 8.0 * 16.0)
    assert e == pytest.approx(ke + 5.0 * 2.0)
    frame["x"], frame["y"] = np.array([0.0, 0.9]), np.zeros(2)
    e, ke = physics.total_energy(frame, 10.0, g=5.0)
    assert e == pytest.approx(ke + physics.lj_energy(0.9, 1.0))
