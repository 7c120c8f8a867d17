# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Identities the contact law must satisfy, checked on gran/lj output alone, in the launcher and
in every PLUGIN host: the force is minus the gradient of the energy, rigid motion feels no
friction, every contact dissipates, and pair angular momentum is conserved. (The kernel checks
the same identities on its pure functions: reference/tests/test_contact.cpp.)"""

import re

import numpy as np
import pytest

from analysis.lammps_files import read_dump, write_sphere_data
from tests.support import contact_model, hosts
from tests.support.decks import FORCE_DUMP, HEADER_2D
from tests.support.pairs import (
    BOX,
    TYPE_DIAMETERS,
    TYPE_LAWS,
    TYPE_PAIRS,
    pair_configurations,
    place,
)
from tests.support.runs import forces_deck

pytestmark = pytest.mark.parametrize("engine", hosts.MODES)


def cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


@pytest.mark.parametrize("dj", [0.9, 0.33])
def test_force_is_minus_energy_gradient(lammps, engine, tmp_path, dj):
    di, h = 1.0, 1e-6
    sigma = 0.5 * (di + dj)
    ratios = [0.86, 0.92, 1.0, 1.06, 1.1]
    lines = [
        HEADER_2D.replace("newton ${newton}", "newton on"),
        "atom_modify map array\nregion box block -10 10 -10 10 -0.5 0.5\ncreate_box 1 box\n",
        "create_atoms 1 single 0 0 0\ncreate_atoms 1 single 1 0 0\n",
        f"set atom 1 diameter {di}\nset atom 2 diameter {dj}\n",
        "set type 1 density/disc 1.2732395447\npair_style gran/lj\n",
        "pair_coeff * * 1.7 5 5 0.5\nthermo_modify norm no\nvariable fx2 equal fx[2]\n",
    ]
    for q in ratios:
        for k, x in enumerate((q * sigma - h, q * sigma + h, q * sigma)):
            lines.append(f"set atom 2 x {x!r}\nrun 0\n")
            lines.append(f'print "FD {q} {k} $(pe:%.17g) $(v_fx2:%.17g)"\n')
    res = lammps("".join(lines), engine=engine).check()
    rows = [l.split() for l in res.stdout.splitlines() if re.match(r"^FD ", l)]
    table = {(float(r[1]), int(r[2])): (float(r[3]), float(r[4])) for r in rows}
    for q in ratios:
        e_minus, e_plus = table[(q, 0)][0], table[(q, 1)][0]
        force = table[(q, 2)][1]
        fd = -(e_plus - e_minus) / (2 * h)
        assert abs(fd - force) <= 1e-6 * max(1.0, abs(force)), (q, fd, force)
        assert np.isclose(
            table[(q, 2)][0], contact_model.energy(q * sigma, di, dj, 1.7), rtol=1e-12
        )


def test_rigid_motion_has_no_friction(lammps, engine, tmp_path):
    """A pair translating and rotating rigidly: zero slip, zero normal speed, so the force is the
    bare LJ repulsion along n and there is no torque."""
    rng = np.random.default_rng(7)
    atoms, expect = [], []
    for k in range(8):
        di, dj = rng.uniform(0.9, 1.0), (0.33 if k % 2 else rng.uniform(0.9, 1.0))
        r = rng.uniform(0.85, 1.12) * 0.5 * (di + dj)
        c = np.array([8.0 + 10 * k, 40.0])
        n = np.array([np.cos(1.3 * k), np.sin(1.3 * k)])
        omega, vel = rng.normal(0, 2), rng.normal(0, 1, 2)
        for a, (x, d) in enumerate(((c + 0.3 * r * n, di), (c - 0.7 * r * n, dj))):
            v = vel + omega * np.array([-(x - c)[1], (x - c)[0]])
            atoms.append(
                dict(id=2 * k + a + 1, type=1, d=d, x=x[0], y=x[1], vx=v[0], vy=v[1], omega=omega)
            )
        f_lj, _, _ = contact_model.contact(
            c + 0.3 * r * n, c - 0.7 * r * n, (0, 0), (0, 0), 0, 0, di, dj, 1.0, 0.0, 0.0, 0.0
        )
        expect += [f_lj, -f_lj]
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    write_sphere_data(run_dir / "pairs.data", (0.0, 100.0, 0.0, 80.0), atoms, ntypes=1)
    lammps(
        HEADER_2D
        + "read_data pairs.data\npair_style gran/lj\npair_coeff * * 1 5 5 0.5\nrun 0\n"
        + FORCE_DUMP,
        variables={"newton": "on"},
        engine=engine,
    ).check()
    got = read_dump(run_dir / "forces.dump")
    f = np.column_stack([got["fx"], got["fy"]])
    expect = np.array(expect)
    scale = np.linalg.norm(expect, axis=1)
    assert np.all(np.linalg.norm(f - expect, axis=1) <= 1e-12 * scale)
    assert np.all(np.abs(got["tqz"]) <= 1e-12 * scale)


@pytest.mark.parametrize("arms", ["contact", "radius"])
def test_contacts_dissipate_and_conserve_angular_momentum(lammps, engine, tmp_path, arms):
    configs = pair_configurations(type_pairs=TYPE_PAIRS, diameters=TYPE_DIAMETERS, seed=99)
    atoms, pairs = place(configs)
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    write_sphere_data(run_dir / "pairs.data", (0.0, BOX, 0.0, BOX), atoms, ntypes=3)
    lammps(
        forces_deck("pairs.data", TYPE_LAWS, arms), variables={"newton": "on"}, engine=engine
    ).check()
    got = read_dump(run_dir / "forces.dump")
    for k, (c, (xi, xj)) in enumerate(zip(configs, pairs)):
        i, j = 2 * k, 2 * k + 1
        fi = np.array([got["fx"][i], got["fy"][i]])
        fj = np.array([got["fx"][j], got["fy"][j]])
        scale = np.linalg.norm(fi) + 1e-300
        assert np.linalg.norm(fi + fj) <= 1e-12 * scale, "Newton's third law"
        rij = xi - xj
        n = rij / np.linalg.norm(rij)
        s = np.array([-n[1], n[0]])
        di, dj = c["d"]
        ai = np.linalg.norm(rij) * di / (di + dj) if arms == "contact" else di / 2
        aj = np.linalg.norm(rij) - ai if arms == "contact" else dj / 2
        slip = (np.subtract(*c["v"])).dot(s) - (ai * c["w"][0] + aj * c["w"][1])
        F = fi.dot(s)
        assert F * slip <= 1e-14 * scale * abs(
            slip
        ), f"pair {k}: friction does work F v_s = {F * slip}"
        L = cross(rij, fi) + got["tqz"][i] + got["tqz"][j]
        if arms == "contact":
            assert abs(L) <= 1e-12 * scale, f"pair {k}: dL/dt = {L}"


def test_single_and_energy_tally_match_the_model(lammps, engine, tmp_path):
    """single() (through compute pair/local) and the energy tally (thermo pe) of every pair
    against the independent model."""
    configs = pair_configurations(type_pairs=TYPE_PAIRS, diameters=TYPE_DIAMETERS, seed=11)
    atoms, pairs = place(configs)
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    write_sphere_data(run_dir / "pairs.data", (0.0, BOX, 0.0, BOX), atoms, ntypes=3)
    extra = (
        "compute pl all pair/local dist eng force p1 p2 p3 p4\n"
        "compute pp all property/local patom1 patom2\n"
        "dump loc all local 1 pairs.local c_pp[1] c_pp[2] c_pl[*]\n"
        "dump_modify loc format float %.17g\nthermo_style custom step pe\n"
        "thermo_modify norm no format float %.17g\n"
    )
    res = lammps(
        forces_deck("pairs.data", TYPE_LAWS).replace("run 0\n", extra + "run 0\n"),
        variables={"newton": "on"},
        engine=engine,
    ).check()
    pe = float([l.split() for l in res.stdout.splitlines() if l.split()[:1] == ["0"]][0][1])
    rows = np.array(
        [
            [float(x) for x in l.split()]
            for l in (run_dir / "pairs.local")
            .read_text()
            .split("ITEM: ENTRIES")[1]
            .splitlines()[1:]
            if l.strip()
        ]
    )
    by_atoms = {(int(r[0]), int(r[1])): r[2:] for r in rows}
    total = 0.0
    for k, (c, (xi, xj)) in enumerate(zip(configs, pairs)):
        eps, gn, gs, mu = TYPE_LAWS[tuple(sorted(c["types"]))]
        r = np.linalg.norm(xi - xj)
        e = contact_model.energy(r, *c["d"], eps)
        total += e
        i, j = 2 * k + 1, 2 * k + 2
        if e == 0.0:
            continue
        flip = (i, j) not in by_atoms
        dist, eng, force, fn, ft, slip, ti = by_atoms[(j, i) if flip else (i, j)]
        a, b = (xj, xi) if flip else (xi, xj)
        va, vb = (c["v"][1], c["v"][0]) if flip else c["v"]
        wa, wb = (c["w"][1], c["w"][0]) if flip else c["w"]
        da, db = (c["d"][1], c["d"][0]) if flip else c["d"]
        f, t_a, _ = contact_model.contact(a, b, va, vb, wa, wb, da, db, eps, gn, gs, mu)
        n = (a - b) / r
        assert dist == pytest.approx(r, rel=1e-12)
        assert eng == pytest.approx(e, rel=1e-9, abs=1e-14)
        assert fn == pytest.approx(f.dot(n), rel=1e-9, abs=1e-12) and force == pytest.approx(fn)
        assert ft == pytest.approx(f.dot([-n[1], n[0]]), rel=1e-9, abs=1e-12)
        assert ti == pytest.approx(t_a, rel=1e-9, abs=1e-12)
    assert pe == pytest.approx(total, rel=1e-12)
