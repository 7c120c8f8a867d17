# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""gran/lj in 3D, in the launcher and in every PLUGIN host: single() (through compute
pair/local) and the energy and virial tallies of every pair of spheres against the independent
model (the forces and torques themselves: tests/engines/test_golden_contacts.py)."""

import numpy as np
import pytest

from analysis.lammps_files import write_sphere_data
from tests.support import contact_model, hosts
from tests.support.pairs import (
    BOX,
    DEPTH,
    TYPE_DIAMETERS,
    TYPE_LAWS,
    TYPE_PAIRS,
    pair_configurations_3d,
    place_3d,
)
from tests.support.runs import forces_deck


def local_rows(path):
    text = path.read_text().split("ITEM: ENTRIES")[1]
    return np.array([[float(x) for x in l.split()] for l in text.splitlines()[1:] if l.strip()])


@pytest.mark.parametrize("engine", hosts.MODES)
def test_single_and_tallies_in_3d_match_the_model(lammps, engine, tmp_path):
    configs = pair_configurations_3d(type_pairs=TYPE_PAIRS, diameters=TYPE_DIAMETERS, seed=12)
    atoms, pairs = place_3d(configs)
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    write_sphere_data(
        run_dir / "pairs.data", (0.0, BOX, 0.0, BOX), atoms, ntypes=3, zbox=(0.0, DEPTH)
    )
    extra = (
        "compute pl all pair/local dist eng force p1 p2 p3 p4\n"
        "compute pp all property/local patom1 patom2\n"
        "dump loc all local 1 pairs.local c_pp[1] c_pp[2] c_pl[*]\n"
        "dump_modify loc format float %.17g\n"
        "thermo_style custom step pe pxx pyy pzz pxy pxz pyz\n"
        "thermo_modify norm no format float %.17g\n"
    )
    res = lammps(
        forces_deck("pairs.data", TYPE_LAWS, dimension=3).replace("run 0\n", extra + "run 0\n"),
        variables={"newton": "on"},
        engine=engine,
    ).check()
    thermo = [l.split() for l in res.stdout.splitlines() if l.split()[:1] == ["0"]][0]
    pe, pressure = float(thermo[1]), np.array([float(x) for x in thermo[2:8]])
    by_atoms = {(int(r[0]), int(r[1])): r[2:] for r in local_rows(run_dir / "pairs.local")}
    total, virial, sliding, sticking = 0.0, np.zeros(6), 0, 0
    for k, (c, (xi, xj)) in enumerate(zip(configs, pairs)):
        eps, gn, gs, mu = TYPE_LAWS[tuple(sorted(c["types"]))]
        r = np.linalg.norm(xi - xj)
        e = contact_model.energy(r, *c["d"], eps)
        total += e
        f, t_i, t_j = contact_model.contact3d(xi, xj, *c["v"], *c["w"], *c["d"], eps, gn, gs, mu)
        rij = xi - xj
        virial += [rij[a] * f[b] for a, b in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]
        i, j = 2 * k + 1, 2 * k + 2
        flip = (i, j) not in by_atoms
        dist, eng, force, fn, ft, slip, ti = by_atoms[(j, i) if flip else (i, j)]
        n = rij / r
        f_t = f - (f @ n) * n
        assert dist == pytest.approx(r, rel=1e-12)
        assert eng == pytest.approx(e, rel=1e-9, abs=1e-14)
        assert fn == pytest.approx(f @ n, rel=1e-9, abs=1e-12) and force == pytest.approx(fn)
        assert ft == pytest.approx(np.linalg.norm(f_t), rel=1e-9, abs=1e-12)
        # single() of (j, i) has the same normal force, |f_t| and |v_t|, and j's torque
        assert ti == pytest.approx(np.linalg.norm(t_j if flip else t_i), rel=1e-9, abs=1e-12)
        if gs > 0 and mu > 0 and ft > 0:
            viscous = ft < mu * abs(fn) * (1 - 1e-12)
            # the viscous branch: |f_t| = gamma_s |v_t|; the Coulomb cap: below it
            assert slip == pytest.approx(ft / gs, rel=1e-9) if viscous else slip > ft / gs
            sticking += viscous
            sliding += not viscous
    assert pe == pytest.approx(total, rel=1e-12)
    assert sticking >= 4 and sliding >= 4, (sticking, sliding)
    # the pressure tensor: sum of m v v (masses d^2, as the data file has them) and the virial
    kinetic = np.zeros(6)
    for a in atoms:
        v = np.array([a["vx"], a["vy"], a["vz"]])
        kinetic += a["d"] ** 2 * np.array(
            [v[p] * v[q] for p, q in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]
        )
    volume = BOX * BOX * DEPTH
    np.testing.assert_allclose(pressure, (kinetic + virial) / volume, rtol=1e-9, atol=1e-14)
