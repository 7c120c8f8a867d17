# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Golden contacts: gran/lj forces and torques after 'run 0' on isolated pairs, against the
independent numpy implementation of MODEL.md in contact_model.py (relative error <= 1e-10)."""

import numpy as np
import pytest

from analysis.lammps_files import read_dump, write_sphere_data
from tests.plugin import contact_model, hosts
from tests.plugin.decks import FORCE_DUMP, HEADER_2D

# type pairs carry different coefficients so that the per-pair lookup is exercised
COEFFS = {(1, 1): (1.0, 5.0, 5.0, 0.5), (1, 2): (1.3, 4.0, 6.0, 0.4), (1, 3): (0.8, 2.0, 0.0, 0.5),
          (2, 2): (1.0, 5.0, 5.0, 0.5), (2, 3): (1.0, 5.0, 5.0, 0.0), (3, 3): (1.0, 0.0, 5.0, 0.5)}
BOX = 120.0
SPACING = 6.0


def pair_configurations(seed=20011304):
    """At least 20 pairs: overlaps from deep to grazing, grain-grain and grain-base, spins,
    viscous and Coulomb-capped friction, all type pairs, and one pair across x = 0."""
    rng = np.random.default_rng(seed)
    ratios = [0.84, 0.88, 0.92, 0.96, 1.0, 1.04, 1.08, 1.11, 1.12, 1.1224]
    type_pairs = [(1, 1), (1, 2), (1, 3), (3, 3), (2, 3)]
    diam = {1: (0.9, 1.0), 2: (0.33, 0.33), 3: (0.9, 1.0)}
    configs = []
    for k in range(30):
        ti, tj = type_pairs[k % len(type_pairs)]
        di = rng.uniform(*diam[ti])
        dj = rng.uniform(*diam[tj])
        sigma = 0.5 * (di + dj)
        r = ratios[k % len(ratios)] * sigma
        angle = rng.uniform(0, 2 * np.pi)
        # small relative speeds give the viscous branch, large ones the Coulomb cap
        speed = 0.02 if k % 3 == 0 else (0.5 if k % 3 == 1 else 4.0)
        vi, vj = rng.normal(0, speed, 2), rng.normal(0, speed, 2)
        wi = rng.normal(0, speed) if ti != 2 else 0.0
        wj = rng.normal(0, speed) if tj != 2 else 0.0
        configs.append(dict(types=(ti, tj), d=(di, dj), r=r, angle=angle, v=(vi, vj), w=(wi, wj)))
    return configs


def place(configs):
    atoms, pairs = [], []
    per_row = int(BOX // SPACING) - 1
    for k, c in enumerate(configs):
        cx = SPACING * (1 + k % per_row)
        cy = SPACING * (1 + k // per_row)
        if k == len(configs) - 4:
            cx = 0.0    # straddles the periodic boundary (not a grazing pair: ill-conditioned)
        n = np.array([np.cos(c["angle"]), np.sin(c["angle"])])
        xi = np.array([cx, cy]) + 0.5 * c["r"] * n
        xj = np.array([cx, cy]) - 0.5 * c["r"] * n
        # positions as LAMMPS stores them (wrapped), and j's periodic image as LAMMPS builds it
        xi[0], xj[0] = xi[0] % BOX, xj[0] % BOX
        for a, (x, t, d, v, w) in enumerate(zip((xi, xj), c["types"], c["d"], c["v"], c["w"])):
            atoms.append(dict(id=2 * k + a + 1, type=t, d=d, x=x[0], y=x[1], vx=v[0],
                              vy=v[1], omega=w))
        xj_image = xj + np.array([BOX * np.round((xi[0] - xj[0]) / BOX), 0.0])
        pairs.append((xi, xj_image))
    return atoms, pairs


def expected(configs, pairs, arms="contact"):
    f = np.zeros((2 * len(configs), 2))
    t = np.zeros(2 * len(configs))
    regimes = {"viscous": 0, "coulomb": 0}
    for k, (c, (xi, xj)) in enumerate(zip(configs, pairs)):
        key = tuple(sorted(c["types"]))
        eps, gn, gs, mu = COEFFS[key]
        fi, ti, tj = contact_model.contact(xi, xj, *c["v"], *c["w"], *c["d"], eps, gn, gs, mu, arms)
        f[2 * k], f[2 * k + 1] = fi, -fi
        t[2 * k], t[2 * k + 1] = ti, tj
        n = (xi - xj) / np.linalg.norm(xi - xj)
        ft = abs(fi.dot([-n[1], n[0]]))
        fn = abs(fi.dot(n))
        if ft > 0 and np.isclose(ft, mu * fn, rtol=1e-12):
            regimes["coulomb"] += 1
        elif ft > 0:
            regimes["viscous"] += 1
    return f, t, regimes


def deck(arms):
    coeffs = "".join(f"pair_coeff {i} {j} {' '.join(map(str, c))}\n" for (i, j), c in COEFFS.items())
    return HEADER_2D + f"""read_data pairs.data
pair_style gran/lj arms {arms}
{coeffs}neighbor 0.3 bin
run 0
""" + FORCE_DUMP


@pytest.mark.parametrize("mode", hosts.MODES)
@pytest.mark.parametrize("newton", ["on", "off"])
@pytest.mark.parametrize("arms", ["contact", "radius"])
def test_forces_and_torques_match_independent_model(lammps, tmp_path, mode, newton, arms):
    configs = pair_configurations()
    atoms, pairs = place(configs)
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    write_sphere_data(run_dir / "pairs.data", (0.0, BOX, 0.0, BOX), atoms, ntypes=3)
    lammps(deck(arms), variables={"newton": newton}, mode=mode).check()
    got = read_dump(run_dir / "forces.dump")
    f_exp, t_exp, regimes = expected(configs, pairs, arms)
    assert regimes["viscous"] >= 4 and regimes["coulomb"] >= 4, regimes

    f_got = np.column_stack([got["fx"], got["fy"]])
    scale = np.maximum(np.linalg.norm(f_exp, axis=1), 1e-300)
    rel_f = np.linalg.norm(f_got - f_exp, axis=1) / scale
    assert rel_f.max() <= 1e-10, f"worst force error {rel_f.max():.3e} at atom {rel_f.argmax() + 1}"
    d = np.array([a["d"] for a in atoms])
    rel_t = np.abs(got["tqz"] - t_exp) / (np.abs(t_exp) + 1e-16 * scale * d)
    nonzero = np.abs(t_exp) > 0
    assert rel_t[nonzero].max() <= 1e-10, f"worst torque error {rel_t[nonzero].max():.3e}"
    assert np.all(got["tqz"][~nonzero] == 0.0)
