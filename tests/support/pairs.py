# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The golden contact pairs: isolated pairs of grains (type 1) and of a grain and a base disk
(type 2, at rest and not spinning, as the base is at a whole cycle), written as a LAMMPS data
file that every engine reads, with the forces and torques the independent model expects."""

import numpy as np

from tests.support import contact_model

BOX = 120.0
SPACING = 6.0
DIAMETERS = {1: (0.9, 1.0), 2: (0.33, 0.33)}

# LAMMPS looks the law up per type pair: types 1 and 3 are grains, 2 a base disk, and each type
# pair has its own (eps, gamma_n, gamma_s, mu). The kernel has one law for every pair (docs/model.md).
TYPE_LAWS = {
    (1, 1): (1.0, 5.0, 5.0, 0.5),
    (1, 2): (1.3, 4.0, 6.0, 0.4),
    (1, 3): (0.8, 2.0, 0.0, 0.5),
    (2, 2): (1.0, 5.0, 5.0, 0.5),
    (2, 3): (1.0, 5.0, 5.0, 0.0),
    (3, 3): (1.0, 0.0, 5.0, 0.5),
}
TYPE_PAIRS = ((1, 1), (1, 2), (1, 3), (3, 3), (2, 3))
TYPE_DIAMETERS = DIAMETERS | {3: (0.9, 1.0)}


# centre distances of the test pairs in units of their contact distance: deep to grazing, up to
# the cutoff 2^(1/6)
OVERLAPS = (0.84, 0.88, 0.92, 0.96, 1.0, 1.04, 1.08, 1.11, 1.12, 1.1224)


def pair_configurations(seed=20011304, type_pairs=((1, 1), (1, 2)), diameters=DIAMETERS):
    """30 pairs: overlaps from deep to grazing, grain-grain and grain-base, spins, viscous and
    Coulomb-capped friction, and one pair across x = 0. Type 2 stands for a base disk: it neither
    moves nor spins."""
    rng = np.random.default_rng(seed)
    configs = []
    for k in range(30):
        types = type_pairs[k % len(type_pairs)]
        di = rng.uniform(*diameters[types[0]])
        dj = rng.uniform(*diameters[types[1]])
        r = OVERLAPS[k % len(OVERLAPS)] * 0.5 * (di + dj)
        angle = rng.uniform(0, 2 * np.pi)
        # small relative speeds give the viscous branch, large ones the Coulomb cap
        speed = 0.02 if k % 3 == 0 else (0.5 if k % 3 == 1 else 4.0)
        v = [rng.normal(0, speed, 2) for _ in types]
        w = [rng.normal(0, speed) for _ in types]
        v = [vk if t != 2 else np.zeros(2) for vk, t in zip(v, types)]
        w = [wk if t != 2 else 0.0 for wk, t in zip(w, types)]
        configs.append(dict(types=types, d=(di, dj), r=r, angle=angle, v=tuple(v), w=tuple(w)))
    return configs


def place(configs):
    """Atoms (wrapped positions, as LAMMPS stores them) and, per pair, the positions of i and of
    the periodic image of j that it interacts with."""
    atoms, pairs = [], []
    per_row = int(BOX // SPACING) - 1
    for k, c in enumerate(configs):
        cx = SPACING * (1 + k % per_row)
        cy = SPACING * (1 + k // per_row)
        if k == len(configs) - 4:
            cx = 0.0  # straddles the periodic boundary (not a grazing pair: ill-conditioned)
        n = np.array([np.cos(c["angle"]), np.sin(c["angle"])])
        xi = np.array([cx, cy]) + 0.5 * c["r"] * n
        xj = np.array([cx, cy]) - 0.5 * c["r"] * n
        xi[0], xj[0] = xi[0] % BOX, xj[0] % BOX
        for a, (x, t, d, v, w) in enumerate(zip((xi, xj), c["types"], c["d"], c["v"], c["w"])):
            atoms.append(
                dict(id=2 * k + a + 1, type=t, d=d, x=x[0], y=x[1], vx=v[0], vy=v[1], omega=w)
            )
        xj_image = xj + np.array([BOX * np.round((xi[0] - xj[0]) / BOX), 0.0])
        pairs.append((xi, xj_image))
    return atoms, pairs


def expected(configs, pairs, law_of, arms="contact"):
    """Forces (2 per pair), torques and how many pairs sit in each friction regime, from the
    independent model; law_of(types) gives (eps, gamma_n, gamma_s, mu) of a type pair."""
    f = np.zeros((2 * len(configs), 2))
    t = np.zeros(2 * len(configs))
    regimes = {"viscous": 0, "coulomb": 0}
    for k, (c, (xi, xj)) in enumerate(zip(configs, pairs)):
        law = law_of(tuple(sorted(c["types"])))
        fi, ti, tj = contact_model.contact(xi, xj, *c["v"], *c["w"], *c["d"], *law, arms)
        f[2 * k], f[2 * k + 1] = fi, -fi
        t[2 * k], t[2 * k + 1] = ti, tj
        n = (xi - xj) / np.linalg.norm(xi - xj)
        ft = abs(fi.dot([-n[1], n[0]]))
        fn = abs(fi.dot(n))
        if ft > 0 and np.isclose(ft, law[3] * fn, rtol=1e-12):
            regimes["coulomb"] += 1
        elif ft > 0:
            regimes["viscous"] += 1
    return f, t, regimes


# ------------------------------------------------------------------------------------------
# spheres in 3D: the same pairs in space, in a box BOX x BOX x DEPTH (the pairs at mid-depth)

DEPTH = 12.0


def pair_configurations_3d(seed=20011305, type_pairs=((1, 1), (1, 2)), diameters=DIAMETERS):
    """36 pairs of spheres along random directions in space: overlaps from deep to grazing,
    grain-grain and grain-base (unequal radii), angular velocities about every axis, relative
    speeds from slow (the viscous branch: sticking) to fast (the Coulomb cap: sliding), and one
    pair across x = 0. Type 2 stands for a base disk, which neither moves nor spins; a grain meets
    it in the xy plane (n_z = 0), where a base sphere and the 3D cell's base rod (docs/model.md
    "The cell in 3D") are the same partner."""
    rng = np.random.default_rng(seed)
    configs = []
    for k in range(36):
        types = type_pairs[k % len(type_pairs)]
        di = rng.uniform(*diameters[types[0]])
        dj = rng.uniform(*diameters[types[1]])
        r = OVERLAPS[k % len(OVERLAPS)] * 0.5 * (di + dj)
        n = rng.normal(size=3)
        if 2 in types:
            n[2] = 0.0
        speed = 0.02 if k % 3 == 0 else (0.5 if k % 3 == 1 else 4.0)
        v = [rng.normal(0, speed, 3) if t != 2 else np.zeros(3) for t in types]
        w = [rng.normal(0, speed, 3) if t != 2 else np.zeros(3) for t in types]
        configs.append(
            dict(types=types, d=(di, dj), r=r, n=n / np.linalg.norm(n), v=tuple(v), w=tuple(w))
        )
    return configs


def place_3d(configs):
    """Atoms (wrapped positions) and, per pair, the positions of i and of the image of j."""
    atoms, pairs = [], []
    per_row = int(BOX // SPACING) - 1
    for k, c in enumerate(configs):
        centre = np.array([SPACING * (1 + k % per_row), SPACING * (1 + k // per_row), 0.5 * DEPTH])
        if k == len(configs) - 4:
            centre[0] = 0.0  # straddles the periodic boundary
        xi = centre + 0.5 * c["r"] * c["n"]
        xj = centre - 0.5 * c["r"] * c["n"]
        xi[0], xj[0] = xi[0] % BOX, xj[0] % BOX
        for a, (x, t, d, v, w) in enumerate(zip((xi, xj), c["types"], c["d"], c["v"], c["w"])):
            atoms.append(
                dict(
                    id=2 * k + a + 1,
                    type=t,
                    d=d,
                    x=x[0],
                    y=x[1],
                    z=x[2],
                    vx=v[0],
                    vy=v[1],
                    vz=v[2],
                    omega=tuple(w),
                )
            )
        xj_image = xj + np.array([BOX * np.round((xi[0] - xj[0]) / BOX), 0.0, 0.0])
        pairs.append((xi, xj_image))
    return atoms, pairs


def expected_3d(configs, pairs, law_of, arms="contact"):
    """Forces (3-vectors, 2 per pair), torques (3-vectors) and how many pairs sit in each
    friction regime, from the independent model."""
    f = np.zeros((2 * len(configs), 3))
    t = np.zeros((2 * len(configs), 3))
    regimes = {"viscous": 0, "coulomb": 0}
    for k, (c, (xi, xj)) in enumerate(zip(configs, pairs)):
        law = law_of(tuple(sorted(c["types"])))
        fi, ti, tj = contact_model.contact3d(xi, xj, *c["v"], *c["w"], *c["d"], *law, arms)
        f[2 * k], f[2 * k + 1] = fi, -fi
        t[2 * k], t[2 * k + 1] = ti, tj
        n = (xi - xj) / np.linalg.norm(xi - xj)
        fn = abs(fi @ n)
        ft = np.linalg.norm(fi - (fi @ n) * n)
        if ft > 0 and np.isclose(ft, law[3] * fn, rtol=1e-12):
            regimes["coulomb"] += 1
        elif ft > 0:
            regimes["viscous"] += 1
    return f, t, regimes
