# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The cell's contacts (docs/model.md, "The cell in 3D") in the launcher and in every PLUGIN host:
the forces and torques of fix wall/cell's walls and of fix base/contact's rods on spheres, with
the base (and the walls with it) moving, against the independent model's wall3d and rod3d, to
1e-10; sticking and sliding contacts, both arms rules; the walls' energy and their forces."""

import numpy as np
import pytest

from analysis import engines
from analysis.lammps_files import read_dump, write_sphere_data
from tests.support import contact_model, hosts
from tests.support.decks import FORCE_DUMP_3D, header
from tests.support.pairs import OVERLAPS

BOX = 120.0
SPACING = 6.0
# the grains' own law (eps, gamma_n, gamma_s, mu) and the walls' (mu_w, gamma_s_w), unlike it
GRAINS = (1.3, 4.0, 6.0, 0.4)
WALL_FRICTION = (0.3, 2.5)
# the base's motion and the step at which the forces are taken: the base is moving up
AMPLITUDE, FREQUENCY, DT, STEP = 1.0, 0.5, 0.005, 37
BASE_D = 0.33


def base_motion():
    """The base's speed at STEP, 2 pi f A sin 2 pi f t (fix vibrate takes the base's positions
    when it starts as those of this step)."""
    omega = 2 * np.pi * FREQUENCY
    return AMPLITUDE * omega * np.sin(omega * STEP * DT)


def grains(count, seed):
    """Diameters, distances to the contact in units of its contact distance (deep to grazing),
    velocities and spins from slow (sticking) to fast (sliding), about every axis."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        speed = 0.02 if k % 3 == 0 else (0.5 if k % 3 == 1 else 4.0)
        out.append(
            dict(
                d=rng.uniform(0.9, 1.0),
                overlap=OVERLAPS[k % len(OVERLAPS)],
                v=rng.normal(0, speed, 3),
                w=rng.normal(0, speed, 3),
                angle=rng.uniform(0, 2 * np.pi),
                depth=rng.uniform(-1.2, 1.2),
            )
        )
    return out


def site(k):
    per_row = int(BOX // SPACING) - 1
    return SPACING * (1 + k % per_row), SPACING * (1 + k // per_row)


def atom(k, t, d, x, v=(0.0, 0.0, 0.0), w=(0.0, 0.0, 0.0)):
    return dict(
        id=k, type=t, d=d, x=x[0], y=x[1], z=x[2], vx=v[0], vy=v[1], vz=v[2], omega=tuple(w)
    )


def forces(tmp_path, engine, atoms, zbox, boundary, fixes, arms, thermo=""):
    """Forces, torques (sorted by id) and the log after 'run 0' at STEP of the atoms under
    gran/lj (grains GRAINS, grain-base pairs to fix base/contact), fix vibrate on type 2 (the
    base moving up at STEP) and the fixes."""
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    write_sphere_data(run_dir / "cell.data", (0.0, BOX, 0.0, BOX), atoms, ntypes=2, zbox=zbox)
    law = " ".join(map(str, GRAINS))
    deck = (
        header(boundary=boundary, dimension=3)
        + f"read_data cell.data\npair_style gran/lj arms {arms}\n"
        + f"pair_coeff * * {law}\npair_coeff 1 2 {law} 0\npair_coeff 2 2 {law} 0\n"
        + "group grains type 1\ngroup base type 2\n"
        + f"timestep {DT}\nreset_timestep {STEP}\n"
        + f"fix base_motion base vibrate {AMPLITUDE} {FREQUENCY}\n"
        + fixes
        + "thermo_style custom step pe "
        + thermo
        + "\nthermo_modify norm no format float %.17g\nrun 0\n"
        + FORCE_DUMP_3D
    )
    res = engines.run_lammps(deck, run_dir, variables={"newton": "on"}, engine=engine).check()
    got = read_dump(run_dir / "forces.dump")
    f = np.column_stack([got["fx"], got["fy"], got["fz"]])
    t = np.column_stack([got["tqx"], got["tqy"], got["tqz"]])
    return f, t, res.stdout


def regime(f, n, mu):
    """'coulomb' where |f_t| = mu |f_n| (sliding), 'viscous' where below (sticking), else None."""
    fn = abs(f @ n)
    ft = np.linalg.norm(f - (f @ n) * n)
    if ft == 0:
        return None
    return "coulomb" if np.isclose(ft, mu * fn, rtol=1e-12) else "viscous"


def assert_close(f_got, t_got, f_exp, t_exp):
    scale = np.maximum(np.linalg.norm(f_exp, axis=1), 1e-300)
    rel_f = np.linalg.norm(f_got - f_exp, axis=1) / scale
    assert rel_f.max() <= 1e-10, f"worst force error {rel_f.max():.3e} at atom {rel_f.argmax() + 1}"
    t_norm = np.linalg.norm(t_exp, axis=1)
    rel_t = np.linalg.norm(t_got - t_exp, axis=1) / (t_norm + 1e-16 * scale)
    assert (
        rel_t.max() <= 1e-10
    ), f"worst torque error {rel_t.max():.3e} at atom {rel_t.argmax() + 1}"


def thermo_row(stdout, step):
    rows = [l.split() for l in stdout.splitlines() if l.split()[:1] == [str(step)]]
    return [float(x) for x in rows[0][1:]]


ZLO, ZHI = -1.5, 1.4  # the walls, inside the box [-2, 2] in z


@pytest.mark.parametrize("engine", hosts.MODES)
@pytest.mark.parametrize("arms", ["contact", "radius"])
def test_walls_match_the_model(tmp_path, engine, arms):
    v_base = base_motion()
    assert v_base > 1.0  # the walls move
    mu_w, gamma_s_w = WALL_FRICTION
    atoms, expected = [], []
    walls_energy, on_wall = 0.0, np.zeros(2)
    for k, g in enumerate(grains(40, seed=28)):
        lower = k % 2 == 0
        z_wall = ZLO if lower else ZHI
        r = g["overlap"] * 0.5 * g["d"]
        x = np.array([*site(k), z_wall + r if lower else z_wall - r])
        atoms.append(atom(k + 1, 1, g["d"], x, g["v"], g["w"]))
        f, t = contact_model.wall3d(
            x,
            g["v"],
            g["w"],
            g["d"],
            z_wall,
            (0.0, v_base, 0.0),
            *GRAINS[:2],
            gamma_s_w,
            mu_w,
            arms,
        )
        expected.append((f, t))
        walls_energy += contact_model.energy(r, g["d"], 0.0, GRAINS[0])
        on_wall[0 if lower else 1] -= f[2]
    # the base: one disk far from every grain
    atoms.append(atom(len(atoms) + 1, 2, BASE_D, (BOX / 2, BOX - 3.0, 0.0)))
    fixes = (
        f"fix walls grains wall/cell zlo {ZLO} zhi {ZHI} mu_w {mu_w} gamma_s_w {gamma_s_w} "
        "vibrate base_motion\n"
    )
    f_got, t_got, out = forces(
        tmp_path, engine, atoms, (-2.0, 2.0), "p f f", fixes, arms, "f_walls f_walls[1] f_walls[2]"
    )
    f_exp = np.array([e[0] for e in expected] + [np.zeros(3)])
    t_exp = np.array([e[1] for e in expected] + [np.zeros(3)])
    assert_close(f_got, t_got, f_exp, t_exp)
    regimes = [regime(f, np.array([0.0, 0.0, 1.0]), mu_w) for f, _ in expected]
    assert regimes.count("viscous") >= 4 and regimes.count("coulomb") >= 4, regimes
    assert np.abs(t_exp).max(axis=0)[:2].min() > 1e-2  # torques about x and y
    pe, energy, lower, upper = thermo_row(out, STEP)
    assert energy == pytest.approx(walls_energy, rel=1e-12)
    assert pe == pytest.approx(walls_energy, rel=1e-12)  # no grain touches another
    np.testing.assert_allclose([lower, upper], on_wall, rtol=1e-12)


@pytest.mark.parametrize("engine", hosts.MODES)
@pytest.mark.parametrize("arms", ["contact", "radius"])
def test_rods_match_the_model(tmp_path, engine, arms):
    v_base = base_motion()
    atoms, expected = [], []
    configs = grains(40, seed=29)
    for k, g in enumerate(configs):
        # each grain near one base disk (at z = 0), at any depth along its rod
        axis = np.array([*site(k), 0.0])
        r = g["overlap"] * 0.5 * (g["d"] + BASE_D)
        x = axis + r * np.array([np.cos(g["angle"]), np.sin(g["angle"]), 0.0])
        x[2] = g["depth"]
        atoms.append(atom(2 * k + 1, 1, g["d"], x, g["v"], g["w"]))
        atoms.append(atom(2 * k + 2, 2, BASE_D, axis))
        f, t = contact_model.rod3d(
            x, g["v"], g["w"], g["d"], axis[:2], (0.0, v_base, 0.0), BASE_D, *GRAINS, arms
        )
        expected += [(f, t), (np.zeros(3), np.zeros(3))]
    f_got, t_got, _ = forces(
        tmp_path,
        engine,
        atoms,
        (-2.0, 2.0),
        "p f p",
        "fix base_contact grains base/contact base_motion\n",
        arms,
    )
    f_exp = np.array([e[0] for e in expected])
    t_exp = np.array([e[1] for e in expected])
    assert_close(f_got, t_got, f_exp, t_exp)
    regimes = []
    for k, (f, _) in enumerate(expected[::2]):
        x = np.array([atoms[2 * k][c] for c in "xyz"])
        n = x - np.array([atoms[2 * k + 1]["x"], atoms[2 * k + 1]["y"], x[2]])
        regimes.append(regime(f, n / np.linalg.norm(n), GRAINS[3]))
    assert regimes.count("viscous") >= 4 and regimes.count("coulomb") >= 4, regimes
    # the rods push in the plane only, but friction acts along them too
    assert np.abs(f_exp[::2, 2]).max() > 1e-2 and np.abs(t_exp[::2, :2]).max() > 1e-2
