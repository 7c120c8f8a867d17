# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A dense, many-contact 2D configuration for the pair style's tests (lists, batches, ranks,
restarts, hosts): jittered grains above a row of base disks, random velocities and spins, fully
reproducible from a seed."""

import numpy as np

from analysis.lammps_files import write_sphere_data

WIDTH, HEIGHT = 30.0, 24.0


def dense_packing(path, seed=5, rows=16):
    rng = np.random.default_rng(seed)
    atoms = []
    for k in range(int(WIDTH / 0.165)):
        atoms.append(
            dict(
                id=len(atoms) + 1,
                type=2,
                d=0.33,
                x=0.165 * k,
                y=1.0,
                vx=0.0,
                vy=rng.normal(0, 0.5),
                omega=0.0,
            )
        )
    for row in range(rows):
        for col in range(int(WIDTH / 0.97)):
            d = rng.uniform(0.9, 1.0)
            atoms.append(
                dict(
                    id=len(atoms) + 1,
                    type=1,
                    d=d,
                    x=(0.97 * col + rng.uniform(-0.02, 0.02) + 0.5 * (row % 2)) % WIDTH,
                    y=1.0 + 0.6 + 0.9 * row + rng.uniform(-0.02, 0.02),
                    vx=rng.normal(0, 1),
                    vy=rng.normal(0, 1),
                    omega=rng.normal(0, 2),
                )
            )
    write_sphere_data(path, (0.0, WIDTH, 0.0, HEIGHT), atoms, ntypes=2)
    return atoms


SETUP = """read_data packing.data
pair_style gran/lj
pair_coeff * * 1 5 5 0.5
group grains type 1
group base type 2
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
fix nve grains nve/sphere disc
fix g grains gravity 5 vector 0 -1 0
fix e2 all enforce2d
timestep 0.005
"""


def setup(neigh):
    """SETUP with gran/lj on the given neighbour list (its keyword neigh: auto, own or lammps)."""
    return SETUP.replace("pair_style gran/lj\n", f"pair_style gran/lj neigh {neigh}\n")
