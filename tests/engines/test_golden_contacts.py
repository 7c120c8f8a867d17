# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Golden contacts on every engine (launcher, each PLUGIN host, the kernel): forces and torques
of the same isolated pairs after 'run 0' / --steps=0, against the independent numpy model of
docs/model.md (contact_model.py), relative error <= 1e-10; disks in 2D and spheres in 3D, and in
3D the contact identities read from each engine's own output."""

import numpy as np
import pytest

from analysis.lammps_files import write_sphere_data
from tests.support import hosts, pairs, runs

# each law switches a term on or off, so that every specialised kernel of both engines is checked
LAWS = {
    "paper": (1.0, 5.0, 5.0, 0.5),
    "stiff_rough": (1.3, 4.0, 6.0, 0.4),
    "no_rotation": (0.8, 2.0, 0.0, 0.5),
    "frictionless": (1.0, 5.0, 5.0, 0.0),
    "undamped": (1.0, 0.0, 5.0, 0.5),
    "conservative": (1.0, 0.0, 0.0, 0.0),
}


def assert_matches_model(got, configs, placed, law_of, arms):
    atoms, pair_positions = placed
    f_exp, t_exp, regimes = pairs.expected(configs, pair_positions, law_of, arms)
    f_got = np.column_stack([got["fx"], got["fy"]])
    scale = np.maximum(np.linalg.norm(f_exp, axis=1), 1e-300)
    rel_f = np.linalg.norm(f_got - f_exp, axis=1) / scale
    assert rel_f.max() <= 1e-10, f"worst force error {rel_f.max():.3e} at atom {rel_f.argmax() + 1}"
    d = np.array([a["d"] for a in atoms])
    nonzero = np.abs(t_exp) > 0
    rel_t = np.abs(got["tqz"] - t_exp) / (np.abs(t_exp) + 1e-16 * scale * d)
    assert (
        not nonzero.any() or rel_t[nonzero].max() <= 1e-10
    ), f"worst torque error {rel_t[nonzero].max():.3e}"
    assert np.all(got["tqz"][~nonzero] == 0.0)
    return regimes


def write_pairs(run_dir, configs, ntypes):
    placed = pairs.place(configs)
    run_dir.mkdir(parents=True)
    write_sphere_data(
        run_dir / "pairs.data", (0.0, pairs.BOX, 0.0, pairs.BOX), placed[0], ntypes=ntypes
    )
    return placed


@pytest.mark.parametrize("engine", runs.ENGINES)
@pytest.mark.parametrize("law", list(LAWS))
@pytest.mark.parametrize("arms", ["contact", "radius"])
def test_forces_and_torques_match_independent_model(tmp_path, engine, law, arms):
    configs = pairs.pair_configurations()
    placed = write_pairs(tmp_path / "state", configs, ntypes=2)
    coeffs = LAWS[law]
    got = runs.forces(
        engine,
        tmp_path / "run",
        tmp_path / "state" / "pairs.data",
        {(1, 1): coeffs, (1, 2): coeffs, (2, 2): coeffs},
        arms,
    )
    regimes = assert_matches_model(got, configs, placed, lambda types: coeffs, arms)
    if coeffs[2] > 0 and coeffs[3] > 0:  # the pairs reach both friction regimes
        assert regimes["viscous"] >= 4 and regimes["coulomb"] >= 4, regimes


# LAMMPS only (the kernel has one law for every pair, docs/model.md), with newton on and off (off:
# a pair across the periodic boundary is computed on both sides)
@pytest.mark.parametrize("engine", hosts.MODES)
@pytest.mark.parametrize("newton", ["on", "off"])
@pytest.mark.parametrize("arms", ["contact", "radius"])
def test_lammps_looks_up_the_law_of_each_type_pair(tmp_path, engine, newton, arms):
    configs = pairs.pair_configurations(type_pairs=pairs.TYPE_PAIRS, diameters=pairs.TYPE_DIAMETERS)
    placed = write_pairs(tmp_path / "state", configs, ntypes=3)
    got = runs.forces(
        engine, tmp_path / "run", tmp_path / "state" / "pairs.data", pairs.TYPE_LAWS, arms, newton
    )
    regimes = assert_matches_model(got, configs, placed, pairs.TYPE_LAWS.__getitem__, arms)
    assert regimes["viscous"] >= 4 and regimes["coulomb"] >= 4, regimes


# -- spheres in 3D -------------------------------------------------------------------------------


def write_pairs_3d(run_dir, atoms, ntypes):
    run_dir.mkdir(parents=True)
    write_sphere_data(
        run_dir / "pairs.data",
        (0.0, pairs.BOX, 0.0, pairs.BOX),
        atoms,
        ntypes=ntypes,
        zbox=(0.0, pairs.DEPTH),
    )
    return run_dir / "pairs.data"


def forces_3d(engine, tmp_path, atoms, law_of_types, arms="contact", newton="on", ntypes=2):
    data = write_pairs_3d(tmp_path / "state", atoms, ntypes)
    got = runs.forces(engine, tmp_path / "run", data, law_of_types, arms, newton, dimension=3)
    return (
        np.column_stack([got["fx"], got["fy"], got["fz"]]),
        np.column_stack([got["tqx"], got["tqy"], got["tqz"]]),
    )


def assert_matches_model_3d(f_got, t_got, f_exp, t_exp, atoms):
    scale = np.maximum(np.linalg.norm(f_exp, axis=1), 1e-300)
    rel_f = np.linalg.norm(f_got - f_exp, axis=1) / scale
    assert rel_f.max() <= 1e-10, f"worst force error {rel_f.max():.3e} at atom {rel_f.argmax() + 1}"
    d = np.array([a["d"] for a in atoms])
    t_norm = np.linalg.norm(t_exp, axis=1)
    nonzero = t_norm > 0
    rel_t = np.linalg.norm(t_got - t_exp, axis=1) / (t_norm + 1e-16 * scale * d)
    assert (
        not nonzero.any() or rel_t[nonzero].max() <= 1e-10
    ), f"worst torque error {rel_t[nonzero].max():.3e}"
    assert np.all(t_got[~nonzero] == 0.0)


@pytest.mark.parametrize("engine", runs.ENGINES)
@pytest.mark.parametrize("law", list(LAWS))
@pytest.mark.parametrize("arms", ["contact", "radius"])
def test_3d_forces_and_torques_match_independent_model(tmp_path, engine, law, arms):
    configs = pairs.pair_configurations_3d()
    atoms, pair_positions = pairs.place_3d(configs)
    coeffs = LAWS[law]
    f_got, t_got = forces_3d(
        engine, tmp_path, atoms, {(1, 1): coeffs, (1, 2): coeffs, (2, 2): coeffs}, arms
    )
    f_exp, t_exp, regimes = pairs.expected_3d(configs, pair_positions, lambda types: coeffs, arms)
    assert_matches_model_3d(f_got, t_got, f_exp, t_exp, atoms)
    if coeffs[2] > 0 and coeffs[3] > 0:  # the pairs stick (viscous) and slide (Coulomb)
        assert regimes["viscous"] >= 4 and regimes["coulomb"] >= 4, regimes
    # spins about every axis give torques along every axis
    if coeffs[2] > 0 and coeffs[3] > 0:
        assert np.all(np.abs(t_exp).max(axis=0) > 1e-2)


@pytest.mark.parametrize("engine", hosts.MODES)
@pytest.mark.parametrize("newton", ["on", "off"])
def test_3d_lammps_looks_up_the_law_of_each_type_pair(tmp_path, engine, newton):
    configs = pairs.pair_configurations_3d(
        type_pairs=pairs.TYPE_PAIRS, diameters=pairs.TYPE_DIAMETERS
    )
    atoms, pair_positions = pairs.place_3d(configs)
    f_got, t_got = forces_3d(engine, tmp_path, atoms, pairs.TYPE_LAWS, newton=newton, ntypes=3)
    f_exp, t_exp, regimes = pairs.expected_3d(configs, pair_positions, pairs.TYPE_LAWS.__getitem__)
    assert_matches_model_3d(f_got, t_got, f_exp, t_exp, atoms)
    assert regimes["viscous"] >= 4 and regimes["coulomb"] >= 4, regimes


PAPER = {(1, 1): LAWS["paper"], (1, 2): LAWS["paper"], (2, 2): LAWS["paper"]}

# The identities below use the engines' output only (no model): the pairs are built so that each
# identity holds exactly in the law, and a sign error in the slip or the torques breaks it.


def pair_rows(atoms, pair_positions, f, t):
    """Per pair: positions (i, image of j), velocities, spins, forces and torques of i and j."""
    for k, (xi, xj) in enumerate(pair_positions):
        a, b = atoms[2 * k], atoms[2 * k + 1]
        v = [np.array([x["vx"], x["vy"], x["vz"]]) for x in (a, b)]
        w = [np.array(x["omega"]) for x in (a, b)]
        yield (xi, xj), v, w, (f[2 * k], f[2 * k + 1]), (t[2 * k], t[2 * k + 1])


def moved(configs, motion):
    """The configurations with each pair's velocities and spins replaced by motion(k, c, xi, xj),
    which returns ((v_i, v_j), (w_i, w_j)); positions as place_3d puts them."""
    _, positions = pairs.place_3d(configs)
    out = []
    for k, (c, (xi, xj)) in enumerate(zip(configs, positions)):
        v, w = motion(k, c, xi, xj)
        out.append(c | dict(v=v, w=w))
    return out


@pytest.mark.parametrize("engine", runs.ENGINES)
def test_3d_rigid_rotation_of_a_pair_has_no_tangential_force(tmp_path, engine):
    rng = np.random.default_rng(3)
    grains = pairs.pair_configurations_3d(type_pairs=((1, 1),))

    def rigid(k, c, xi, xj):
        omega, drift, centre = rng.normal(0, 2, 3), rng.normal(0, 1, 3), rng.normal(0, 1, 3)
        centre += 0.5 * (xi + xj)
        return tuple(drift + np.cross(omega, x - centre) for x in (xi, xj)), (omega, omega)

    configs = moved(grains, rigid)
    atoms, positions = pairs.place_3d(configs)
    f, t = forces_3d(engine, tmp_path, atoms, PAPER)
    for (xi, xj), v, w, (fi, fj), (ti, tj) in pair_rows(atoms, positions, f, t):
        n = (xi - xj) / np.linalg.norm(xi - xj)
        scale = 1.0 + np.linalg.norm(fi)
        assert np.linalg.norm(fi - (fi @ n) * n) <= 1e-12 * scale
        assert np.linalg.norm(ti) <= 1e-12 * scale and np.linalg.norm(tj) <= 1e-12 * scale


@pytest.mark.parametrize("engine", runs.ENGINES)
def test_3d_every_contact_dissipates_and_conserves_pair_angular_momentum(tmp_path, engine):
    """No normal relative velocity, so that the repulsion and the normal damping do no work: the
    power of the contact is the friction's, <= 0, and < 0 where the contact points slip."""
    rng = np.random.default_rng(4)

    def tangential_only(k, c, xi, xj):
        n = (xi - xj) / np.linalg.norm(xi - xj)
        v_i, v_j = c["v"]
        rel = v_i - v_j
        return (v_i - (rel @ n) * n, v_j), c["w"]

    configs = moved(pairs.pair_configurations_3d(), tangential_only)
    atoms, positions = pairs.place_3d(configs)
    f, t = forces_3d(engine, tmp_path, atoms, PAPER)
    dissipating = 0
    for (xi, xj), v, w, (fi, fj), (ti, tj) in pair_rows(atoms, positions, f, t):
        scale = 1.0 + np.linalg.norm(fi)
        power = fi @ v[0] + fj @ v[1] + ti @ w[0] + tj @ w[1]
        assert power <= 1e-12 * scale * (1.0 + np.abs(np.concatenate(v + w)).max())
        dissipating += power < -1e-9
        # about an arbitrary point: r_i x f_i + r_j x f_j + tau_i + tau_j = 0
        origin = rng.normal(0, 50, 3)
        total = np.cross(xi - origin, fi) + np.cross(xj - origin, fj) + ti + tj
        assert np.linalg.norm(total) <= 1e-12 * scale * 100.0
    assert dissipating >= 20, dissipating


@pytest.mark.parametrize("engine", runs.ENGINES)
@pytest.mark.parametrize("arms", ["contact", "radius"])
def test_3d_law_in_the_plane_with_spins_about_z_is_the_2d_law(tmp_path, engine, arms):
    """The 2D golden pairs, placed at mid-depth with their spins along z, through the 3D law:
    the 2D engine's forces and torques (another code path), to round-off."""
    configs = pairs.pair_configurations()
    placed = write_pairs(tmp_path / "two" / "state", configs, ntypes=2)
    two = runs.forces(
        engine, tmp_path / "two" / "run", tmp_path / "two/state/pairs.data", PAPER, arms
    )
    atoms3 = [
        a | dict(z=0.5 * pairs.DEPTH, vz=0.0, omega=(0.0, 0.0, a["omega"])) for a in placed[0]
    ]
    f, t = forces_3d(engine, tmp_path / "three", atoms3, PAPER, arms)
    scale = 1e-13 * (1.0 + np.hypot(two["fx"], two["fy"]))
    assert np.all(np.abs(f[:, 0] - two["fx"]) <= scale)
    assert np.all(np.abs(f[:, 1] - two["fy"]) <= scale)
    assert np.all(np.abs(t[:, 2] - two["tqz"]) <= scale)
    assert np.all(f[:, 2] == 0.0) and np.all(t[:, :2] == 0.0)
    assert np.abs(two["tqz"]).max() > 0.1
