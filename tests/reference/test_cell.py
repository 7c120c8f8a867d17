# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The kernel's 3D cell (docs/model.md "The cell in 3D"): its options and what they refuse, the
forces and torques of a state through pairs, walls and rods against the independent model
(tests/support/contact_model.py), also with the walls and rods moving with the base, the z-locked
slab against the kernel's own 2D scene, and physics with expectations of its own: energy
conserved (to O(dt^2)) in a conservative periodic cell, momentum conserved without walls, base or
gravity, a sphere at rest on two rods where gravity balances their repulsion."""

import json

import numpy as np
import pytest

from analysis.lammps_files import write_sphere_data
from tests.reference import kernel
from tests.support import contact_model, pairs, runs

PAPER = dict(eps=1.0, gamma_n=5.0, gamma_s=5.0, mu=0.5)
LAW = tuple(PAPER.values())


def refused(tmp_path, **options):
    out = tmp_path / "out"
    res = kernel.run(out, timeout=20, cwd=tmp_path, **options)
    assert res.returncode == 2, (res.returncode, res.stdout[-500:], res.stderr[-500:])
    assert not out.exists()
    return res.stderr


@pytest.mark.parametrize(
    "options, message",
    [
        (
            dict(dimension=3, gap=0.9),
            "option --gap: value '0.9' is out of range with --cell walls; allowed: gap >= dmax = 1",
        ),
        (
            dict(dimension=3, cell="periodic", gap=2.2),
            "option --gap: value '2.2' is out of range with --cell periodic; allowed: gap > 2 x "
            "2^(1/6) x dmax = 2.2449",
        ),
        (
            dict(dimension=3, cell="periodic"),
            "option --gap: value '1.05' is out of range with --cell periodic",
        ),
        (dict(dimension=3, gap=-1), "option --gap: value '-1' is out of range; allowed: a real"),
        (dict(dimension=3, cell="box"), "allowed: walls | periodic | slab"),
        (dict(dimension=3, field="yes"), "option --field: value 'yes' is of the 2D scene only"),
        (dict(dimension=3, image="yes"), "option --image: value 'yes' is of the 2D scene only"),
        (
            dict(dimension=3, write_data="w.data"),
            "option --write_data: value 'w.data' is of the 2D",
        ),
        (dict(gap=2), "option --gap: value '2' is an option of the 3D cell; allowed: only with"),
        (dict(cell="walls"), "option --cell: value 'walls' is an option of the 3D cell"),
        (dict(mu_w=0), "option --mu_w: value '0' is an option of the 3D cell"),
        (dict(dimension=2, gamma_s_w=1), "option --gamma_s_w: value '1' is an option of the 3D"),
        (dict(dimension=1), "option --dimension: value '1' is not a known choice; allowed: 2 | 3"),
    ],
)
def test_bad_options_are_refused_naming_the_value_and_the_range(tmp_path, options, message):
    stderr = refused(tmp_path, **options)
    assert message in stderr, stderr


def test_a_cell_run_says_what_cell_it_ran(tmp_path):
    small = dict(kernel.SMALL, cycles=3, equilibrate=1, blocks=2, dimension=3)
    for cell, gap, depths in (("walls", 2.0, 2), ("periodic", 3.0, 3), ("slab", 1.05, 1)):
        out = tmp_path / cell
        res = kernel.run(out, timeout=60, cell=cell, gap=gap, **small)
        assert res.returncode == 0, res.stderr[-1000:]
        s = kernel.summary(out)
        assert s["finished"] and s["dimension"] == "3" and s["parameters"]["dimension"] == 3
        assert s["cell"]["kind"] == cell and s["cell"]["depths"] == depths
        assert s["grains"] == 20 * 2 * depths and s["base_disks"] > 0
        assert s["cell"]["walls"] == (cell == "walls")
        if cell == "walls":
            assert (s["box"]["zlo"], s["box"]["zhi"]) == (-1.0, 1.0)
            assert (s["cell"]["mu_w"], s["cell"]["gamma_s_w"]) == (0.5, 5.0)  # the grains'
        assert kernel.series(out).shape == (3, len(s["series"]["columns"]))
        assert s["blocks_done"] == 2 and s["levels_used"] > 0


def test_a_sphere_outside_the_walls_is_an_error_naming_it(tmp_path):
    atoms = [dict(id=1, type=1, d=1.0, m=1.0, x=4.0, y=3.0, z=0.6)]
    write_sphere_data(tmp_path / "s.data", (0, 8, -5, 20), atoms, zbox=(-1, 1))
    res = kernel.run(
        tmp_path / "out",
        timeout=20,
        cwd=tmp_path,
        dimension=3,
        gap=1.05,
        from_data="s.data",
        steps=0,
        dump_forces="f.txt",
    )
    assert res.returncode == 1, res.stderr
    assert "s.data: atom 1 at z = 0.6 is outside the walls at z = -0.525 and 0.525" in res.stderr
    assert not (tmp_path / "f.txt").exists()


def test_the_slab_refuses_a_sphere_out_of_its_plane(tmp_path):
    atoms = [dict(id=1, type=1, d=1.0, x=4.0, y=3.0, vz=0.1)]
    write_sphere_data(tmp_path / "s.data", (0, 8, -5, 20), atoms)
    res = kernel.run(
        tmp_path / "out",
        timeout=20,
        cwd=tmp_path,
        dimension=3,
        cell="slab",
        from_data="s.data",
        steps=0,
        dump_forces="f.txt",
    )
    assert res.returncode == 1 and "atom 1 is not in the slab's plane" in res.stderr, res.stderr


# -- the forces of a state against the independent model ----------------------------------------

GAP = 4.0  # walls at z = -2 and +2
ROD_D = 0.33


def cell_state(rng):
    """Sites 6 apart in x and y, each with one contact of its own: a pair of spheres (the 3D
    golden pairs), a sphere near a wall, or a sphere beside a rod, at overlaps from deep to
    grazing and speeds from sticking to sliding. Returns the atoms and, per site, what it holds."""
    grain_pairs = pairs.pair_configurations_3d(type_pairs=((1, 1),))
    atoms, sites = [], []
    per_row = int(pairs.BOX // pairs.SPACING) - 1

    def add(**a):
        a.setdefault("m", a["d"] ** 3)
        atoms.append(dict(id=len(atoms) + 1, **a))
        return atoms[-1]

    def spin(speed):
        return tuple(rng.normal(0, speed, 3))

    for k in range(len(grain_pairs) + 24):
        centre = np.array([pairs.SPACING * (1 + k % per_row), pairs.SPACING * (1 + k // per_row)])
        speed = (0.02, 0.5, 4.0)[k % 3]
        overlap = pairs.OVERLAPS[k % len(pairs.OVERLAPS)]
        if k < len(grain_pairs):
            c = grain_pairs[k]
            x = [np.r_[centre, 0.0] + s * 0.5 * c["r"] * c["n"] for s in (1, -1)]
            members = [
                add(type=1, d=d, x=p[0], y=p[1], z=p[2], vx=v[0], vy=v[1], vz=v[2], omega=tuple(w))
                for p, d, v, w in zip(x, c["d"], c["v"], c["w"])
            ]
            sites.append(("pair", members))
        elif k % 2 == 0:  # a wall: below the sphere (z = -2) or above it (z = +2)
            d = rng.uniform(0.9, 1.0)
            side = -1 if k % 4 == 0 else 1
            z = side * (0.5 * GAP - overlap * 0.5 * d)
            v = rng.normal(0, speed, 3)
            a = add(
                type=1,
                d=d,
                x=centre[0],
                y=centre[1],
                z=z,
                vx=v[0],
                vy=v[1],
                vz=v[2],
                omega=spin(speed),
            )
            sites.append(("wall", [a, side * 0.5 * GAP]))
        else:  # a rod, the sphere beside it at some depth
            d = rng.uniform(0.9, 1.0)
            angle = rng.uniform(0, 2 * np.pi)
            r = overlap * 0.5 * (d + ROD_D)
            v = rng.normal(0, speed, 3)
            rod = add(type=2, d=ROD_D, m=ROD_D**2, x=centre[0], y=centre[1])
            a = add(
                type=1,
                d=d,
                x=centre[0] + r * np.cos(angle),
                y=centre[1] + r * np.sin(angle),
                z=rng.uniform(-1.0, 1.0),
                vx=v[0],
                vy=v[1],
                vz=v[2],
                omega=spin(speed),
            )
            sites.append(("rod", [a, rod]))
    return atoms, sites


def position(a):
    return np.array([a["x"], a["y"], a.get("z", 0.0)])


def velocity(a):
    return np.array([a.get(k, 0.0) for k in ("vx", "vy", "vz")])


def expected_forces(atoms, sites, law, wall_law, arms):
    """Force and torque on every atom from the model, and the sliding (Coulomb) contacts."""
    f, t = np.zeros((len(atoms), 3)), np.zeros((len(atoms), 3))
    sliding = {"pair": 0, "wall": 0, "rod": 0}
    sticking = dict(sliding)
    for kind, members in sites:
        a = members[0]
        i = a["id"] - 1
        if kind == "pair":
            b = members[1]
            j = b["id"] - 1
            fi, ti, tj = contact_model.contact3d(
                position(a),
                position(b),
                velocity(a),
                velocity(b),
                a["omega"],
                b["omega"],
                a["d"],
                b["d"],
                *law,
                arms,
            )
            f[i], f[j], t[i], t[j] = fi, -fi, ti, tj
            n, mu = position(a) - position(b), law[3]
        elif kind == "wall":
            z_wall = members[1]
            fi, ti = contact_model.wall3d(
                position(a), velocity(a), a["omega"], a["d"], z_wall, np.zeros(3), *wall_law, arms
            )
            f[i], t[i] = fi, ti
            n, mu = np.array([0.0, 0.0, 1.0]), wall_law[3]
        else:
            rod = members[1]
            j = rod["id"] - 1
            fi, ti = contact_model.rod3d(
                position(a),
                velocity(a),
                a["omega"],
                a["d"],
                (rod["x"], rod["y"]),
                np.zeros(3),
                rod["d"],
                *law,
                arms,
            )
            f[i], t[i], f[j] = fi, ti, -fi
            n, mu = np.r_[position(a)[:2] - (rod["x"], rod["y"]), 0.0], law[3]
        n = n / np.linalg.norm(n)
        fn, ft = abs(fi @ n), np.linalg.norm(fi - (fi @ n) * n)
        if ft > 0 and np.isclose(ft, mu * fn, rtol=1e-12):
            sliding[kind] += 1
        elif ft > 0:
            sticking[kind] += 1
    return f, t, sliding, sticking


def kernel_forces(tmp_path, atoms, law, wall_law, arms):
    write_sphere_data(
        tmp_path / "cell.data", (0.0, pairs.BOX, -5.0, pairs.BOX), atoms, zbox=(-GAP / 2, GAP / 2)
    )
    eps, gamma_n, gamma_s, mu = law
    res = kernel.run(
        tmp_path / "out",
        timeout=60,
        cwd=tmp_path,
        dimension=3,
        cell="walls",
        gap=GAP,
        from_data="cell.data",
        steps=0,
        dump_forces="forces.txt",
        g=0,
        eps=eps,
        gamma_n=gamma_n,
        gamma_s=gamma_s,
        mu=mu,
        mu_w=wall_law[3],
        gamma_s_w=wall_law[2],
        arms=arms,
    )
    assert res.returncode == 0, res.stderr[-2000:]
    table = runs.read_kernel_table(tmp_path / "forces.txt")
    assert np.array_equal(table["id"], np.arange(1, len(atoms) + 1))
    return (
        np.column_stack([table["fx"], table["fy"], table["fz"]]),
        np.column_stack([table["tx"], table["ty"], table["tz"]]),
    )


@pytest.mark.parametrize("arms", ["contact", "radius"])
@pytest.mark.parametrize(
    "wall_law", [(1.0, 5.0, 2.0, 0.3), (1.0, 5.0, 0.0, 0.0)], ids=["rough", "frictionless"]
)
def test_forces_of_pairs_walls_and_rods_are_the_model_s(tmp_path, arms, wall_law):
    atoms, sites = cell_state(np.random.default_rng(7))
    f_exp, t_exp, sliding, sticking = expected_forces(atoms, sites, LAW, wall_law, arms)
    f_got, t_got = kernel_forces(tmp_path, atoms, LAW, wall_law, arms)
    scale = np.maximum(np.linalg.norm(f_exp, axis=1), 1e-300)
    rel_f = np.linalg.norm(f_got - f_exp, axis=1) / scale
    assert rel_f.max() <= 1e-10, f"worst force error {rel_f.max():.3e} at atom {rel_f.argmax() + 1}"
    spheres = np.array([a["type"] == 1 for a in atoms])
    t_scale = np.linalg.norm(t_exp, axis=1) + 1e-16 * scale
    rel_t = np.linalg.norm(t_got - t_exp, axis=1) / t_scale
    assert rel_t[spheres].max() <= 1e-10, f"worst torque error {rel_t[spheres].max():.3e}"
    # every kind of contact sticks and slides (the walls only when they have friction)
    assert min(sliding["pair"], sliding["rod"], sticking["pair"], sticking["rod"]) >= 3
    if wall_law[3] > 0:
        assert sliding["wall"] >= 2 and sticking["wall"] >= 2, (sliding, sticking)
    else:
        walls = [m[0]["id"] - 1 for kind, m in sites if kind == "wall"]
        assert np.all(f_got[walls][:, :2] == 0.0) and np.all(t_got[walls] == 0.0)
    assert np.abs(t_exp[spheres]).max(axis=0).min() > 1e-2  # torques along every axis


# -- the slab is the 2D scene -----------------------------------------------------------------


def test_the_slab_is_the_2d_scene_to_round_off(tmp_path):
    """1000 steps of the kernel's 2D scene and of the slab from the same initial state (the
    built grid): the same positions, velocities and spins, to round-off grown by the chaos of the
    flow (measured 7e-14 at step 200, 2e-10 at step 1000); nothing moves across the slab."""
    options = dict(kernel.SMALL, steps=1000, every=100)
    for name, extra in (("plane", {}), ("slab", dict(dimension=3, cell="slab"))):
        res = kernel.run(tmp_path / name, trajectory=tmp_path / f"{name}.txt", **options, **extra)
        assert res.returncode == 0, res.stderr[-1000:]
    plane = np.loadtxt(tmp_path / "plane.txt")  # step id x y vx vy omega
    slab = np.loadtxt(tmp_path / "slab.txt")  # step id x y z vx vy vz wx wy wz
    assert plane.shape == (11 * 40, 7) and slab.shape == (11 * 40, 11)
    assert np.array_equal(plane[:, :2], slab[:, :2])
    assert np.all(slab[:, [4, 7, 8, 9]] == 0.0)
    difference = np.abs(plane[:, 2:] - slab[:, [2, 3, 5, 6, 10]]).max(axis=1)
    assert difference[plane[:, 0] <= 200].max() <= 1e-12
    assert difference.max() <= 1e-8
    assert np.abs(plane[plane[:, 0] == 1000, 4:]).max() > 0.1  # it moved


# -- physics with independent expectations -------------------------------------------------------

WIDTH, DEPTH = 8.0, 3.5


def lattice(rng, speed=1.0):
    """144 spheres on a lattice closer than their cutoff in x and y, 3 depths in a periodic cell
    of width 8 and depth 3.5, random velocities and spins: every sphere in contact."""
    atoms = []
    for iy in range(6):
        for ix in range(8):
            for iz in range(3):
                d = rng.uniform(0.9, 1.0)
                v, w = rng.normal(0, speed, 3), rng.normal(0, speed, 3)
                atoms.append(
                    dict(
                        id=len(atoms) + 1,
                        type=1,
                        d=d,
                        m=d**3,
                        x=ix + 0.5,
                        y=10.0 + iy,
                        z=-DEPTH / 2 + (iz + 0.5) * DEPTH / 3,
                        vx=v[0],
                        vy=v[1],
                        vz=v[2],
                        omega=tuple(w),
                    )
                )
    return atoms


def run_lattice(tmp_path, atoms, steps, every, **law):
    tmp_path.mkdir(exist_ok=True)
    write_sphere_data(tmp_path / "lattice.data", (0, WIDTH, -20, 40), atoms, zbox=(-1.75, 1.75))
    res = kernel.run(
        tmp_path / "out",
        timeout=120,
        cwd=tmp_path,
        dimension=3,
        cell="periodic",
        gap=DEPTH,
        from_data="lattice.data",
        g=0,
        steps=steps,
        trajectory="traj.txt",
        every=every,
        **law,
    )
    assert res.returncode == 0, res.stderr[-2000:]
    rows = np.loadtxt(tmp_path / "traj.txt")
    return [rows[rows[:, 0] == s] for s in np.unique(rows[:, 0])]


def energy(frame, d, m):
    """Kinetic (translation and rotation, I = m d^2/10) and pair energy, periodic in x and z,
    from the model's energy."""
    x, v, w = frame[:, 2:5], frame[:, 5:8], frame[:, 8:11]
    e = 0.5 * (m * (v * v).sum(axis=1)).sum() + 0.5 * (m * d * d / 10 * (w * w).sum(axis=1)).sum()
    for i in range(len(x)):
        r = x[i] - x[i + 1 :]
        r[:, 0] -= WIDTH * np.round(r[:, 0] / WIDTH)
        r[:, 2] -= DEPTH * np.round(r[:, 2] / DEPTH)
        for rij, dj in zip(np.linalg.norm(r, axis=1), d[i + 1 :]):
            e += contact_model.energy(rij, d[i], dj, 1.0)
    return e


def test_energy_of_a_conservative_periodic_cell_is_conserved_to_order_dt_squared(tmp_path):
    """No gravity, base, walls, damping or friction: velocity Verlet keeps the energy up to a
    fluctuation of order dt^2, so halving dt divides it by 4."""
    atoms = lattice(np.random.default_rng(11))
    d, m = np.array([a["d"] for a in atoms]), np.array([a["m"] for a in atoms])
    conservative = dict(gamma_n=0, gamma_s=0, mu=0)
    spread = {}
    for dt, steps in ((0.005, 400), (0.0025, 800)):
        frames = run_lattice(tmp_path / str(dt), atoms, steps, steps // 20, dt=dt, **conservative)
        e = np.array([energy(f, d, m) for f in frames])
        spread[dt] = np.abs(e - e[0]).max() / e[0]
    assert spread[0.005] < 1e-3
    assert 3.0 < spread[0.005] / spread[0.0025] < 5.5, spread


def test_momentum_without_walls_base_or_gravity_is_conserved_while_contacts_dissipate(tmp_path):
    atoms = lattice(np.random.default_rng(12))
    d, m = np.array([a["d"] for a in atoms]), np.array([a["m"] for a in atoms])
    frames = run_lattice(tmp_path, atoms, 400, 400, **PAPER)
    p = [(m[:, None] * f[:, 5:8]).sum(axis=0) for f in frames]
    scale = (m * np.linalg.norm(frames[0][:, 5:8], axis=1)).sum()
    assert np.abs(p[-1] - p[0]).max() <= 1e-12 * scale
    assert energy(frames[-1], d, m) < 0.5 * energy(frames[0], d, m)  # the contacts dissipated


def resting_height(a, sigma, weight):
    """y of a sphere centred above two rods at x = +-a where their repulsions' vertical parts
    carry its weight: 2 F(r) y/r = m g, r^2 = a^2 + y^2 (bisection on the model's force)."""

    def lift(y):
        r = np.hypot(a, y)
        return 2 * 48.0 / r * ((sigma / r) ** 12 - 0.5 * (sigma / r) ** 6) * y / r - weight

    lo, hi = 1e-6, np.sqrt((2 ** (1 / 6) * sigma) ** 2 - a * a)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if lift(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def test_a_sphere_comes_to_rest_on_two_rods_where_their_repulsion_carries_its_weight(tmp_path):
    d, a, g = 0.95, 0.45, 5.0
    sigma = 0.5 * (d + ROD_D)
    atoms = [
        dict(id=1, type=1, d=d, m=d**3, x=4.0, y=0.7, z=0.3, vy=0.2),
        dict(id=2, type=2, d=ROD_D, m=ROD_D**2, x=4.0 - a, y=0.0),
        dict(id=3, type=2, d=ROD_D, m=ROD_D**2, x=4.0 + a, y=0.0),
    ]
    write_sphere_data(tmp_path / "rest.data", (0, WIDTH, -5, 20), atoms, zbox=(-1.75, 1.75))
    res = kernel.run(
        tmp_path / "out",
        timeout=60,
        cwd=tmp_path,
        dimension=3,
        cell="periodic",
        gap=DEPTH,
        from_data="rest.data",
        A=0,
        g=g,
        steps=4000,
        dump_forces="f.txt",
    )
    assert res.returncode == 0, res.stderr[-2000:]
    t = runs.read_kernel_table(tmp_path / "f.txt")
    y = resting_height(a, sigma, d**3 * g)
    assert abs(t["y"][0] - y) < 1e-9, (t["y"][0], y)
    assert abs(t["x"][0] - 4.0) < 1e-12 and t["z"][0] == 0.3 and abs(t["vy"][0]) < 1e-9
    # the rods carry the weight between them
    assert t["fy"][1:].sum() == pytest.approx(-(d**3) * g, rel=1e-9)


def test_summary_of_a_cell_run_is_json_that_reads_back(tmp_path):
    res = kernel.run(
        tmp_path / "out",
        timeout=60,
        dimension=3,
        gap=1.5,
        mu_w=0,
        gamma_s_w=0,
        **dict(kernel.SMALL, cycles=2, equilibrate=0, blocks=1),
    )
    assert res.returncode == 0, res.stderr[-1000:]
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["cell"] | {} == dict(
        kind="walls", gap=1.5, depths=1, walls=True, periodic_z=False, mu_w=0, gamma_s_w=0
    )
    assert s["parameters"]["mu_w"] == 0 and s["parameters"]["cell"] == "walls"


def test_walls_and_rods_move_with_the_base(tmp_path):
    """After 50 steps of a base vibrated at A = 1 (v_base = 2 pi f A sin(2 pi 50/400) = 2.2), the
    forces on a sphere touching a wall and on one beside a rod are the model's with the wall and
    the rod moving at (0, v_base, 0): the forces of a step use the half-step velocities, read
    back from the dump as v - dt/2 f/m (and omega - dt/2 tau/I)."""
    dt, steps, amplitude = 0.005, 50, 1.0
    v_base = 2 * np.pi * 0.5 * amplitude * np.sin(2 * np.pi * steps / 400)
    atoms = [
        dict(id=1, type=1, d=0.95, m=0.95**3, x=4.0, y=10.0, z=-2.0 + 0.59, vy=0.3, vz=-0.25),
        dict(id=2, type=1, d=0.9, m=0.9**3, x=12.0, y=0.7, z=0.4, vx=-0.2, omega=(0, 0, 1.0)),
        dict(id=3, type=2, d=ROD_D, m=ROD_D**2, x=12.0, y=0.0),
    ]
    write_sphere_data(tmp_path / "moving.data", (0, 20, -5, 30), atoms, zbox=(-2, 2))
    res = kernel.run(
        tmp_path / "out",
        timeout=60,
        cwd=tmp_path,
        dimension=3,
        gap=GAP,
        from_data="moving.data",
        g=0,
        A=amplitude,
        steps=steps,
        dump_forces="f.txt",
    )
    assert res.returncode == 0, res.stderr[-2000:]
    t = runs.read_kernel_table(tmp_path / "f.txt")
    moving = np.array([0.0, v_base, 0.0])
    for k, a in enumerate(atoms[:2]):
        x = np.array([t[c][k] for c in ("x", "y", "z")])
        f = np.array([t[c][k] for c in ("fx", "fy", "fz")])
        tau = np.array([t[c][k] for c in ("tx", "ty", "tz")])
        v = np.array([t[c][k] for c in ("vx", "vy", "vz")]) - 0.5 * dt * f / a["m"]
        w = np.array([t[c][k] for c in ("wx", "wy", "wz")]) - 0.5 * dt * tau / (
            a["m"] * a["d"] ** 2 / 10
        )
        if k == 0:
            f_exp, t_exp = contact_model.wall3d(x, v, w, a["d"], -2.0, moving, *LAW)
            n = np.array([0.0, 0.0, 1.0])
        else:
            rod = (t["x"][2], t["y"][2])
            assert rod[1] == pytest.approx(amplitude * (1 - np.cos(2 * np.pi * steps / 400)))
            f_exp, t_exp = contact_model.rod3d(x, v, w, a["d"], rod, moving, ROD_D, *LAW)
            n = np.r_[x[:2] - rod, 0.0] / np.hypot(*(x[:2] - rod))
        assert np.linalg.norm(f_exp - (f_exp @ n) * n) > 0.05, (k, f_exp)  # friction too
        np.testing.assert_allclose(f, f_exp, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(tau, t_exp, rtol=1e-10, atol=1e-12)
