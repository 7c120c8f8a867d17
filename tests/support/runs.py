# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Every engine as a pytest parameter (the launcher, each PLUGIN host, the kernel), and what the
golden contacts ask of an engine: the forces and torques of the state in a data file, and the
reader of the kernel's tables."""

from pathlib import Path

import numpy as np
import pytest

from analysis import engines
from analysis.lammps_files import read_dump
from tests.support import hosts
from tests.support.decks import FORCE_DUMP, FORCE_DUMP_3D, HEADER_2D, HEADER_3D

ENGINES = hosts.MODES + [pytest.param("reference", id="reference")]


def is_lammps(engine: str) -> bool:
    return engine != "reference"


def forces_deck(data, law_of_types, arms="contact", dimension=2) -> str:
    """A LAMMPS deck writing forces.dump after 'run 0' on the state in a data file."""
    coeffs = "".join(
        f"pair_coeff {i} {j} {' '.join(map(str, law))}\n" for (i, j), law in law_of_types.items()
    )
    return (
        (HEADER_3D if dimension == 3 else HEADER_2D)
        + f"read_data {data}\npair_style gran/lj arms {arms}\n"
        + coeffs
        + "run 0\n"
        + (FORCE_DUMP_3D if dimension == 3 else FORCE_DUMP)
    )


def forces(engine, run_dir, data, law_of_types, arms="contact", newton="on", dimension=2):
    """Forces and torques ('id', 'fx', 'fy', 'tqz', sorted by id; in 3D also 'fz', 'tqx', 'tqy')
    of the state in a data file after 'run 0' (LAMMPS) or --steps=0 (the kernel), without
    gravity. law_of_types maps type pairs to (eps, gamma_n, gamma_s, mu); the kernel has one law
    for every pair (docs/model.md)."""
    run_dir = Path(run_dir)
    if is_lammps(engine):
        engines.run_lammps(
            forces_deck(Path(data).resolve(), law_of_types, arms, dimension),
            run_dir,
            variables={"newton": newton},
            engine=engine,
        ).check()
        return read_dump(run_dir / "forces.dump")
    (law,) = set(law_of_types.values())
    eps, gamma_n, gamma_s, mu = law
    params = dict(eps=eps, gamma_n=gamma_n, gamma_s=gamma_s, mu=mu, arms=arms, g=0.0, steps=0)
    files = {"from_data": Path(data).resolve(), "dump_forces": "forces.txt"}
    if dimension == 3:  # the kernel's 3D is the cell: periodic in depth over the file's box
        files |= dict(dimension=3, cell="periodic", gap=depth_of(data))
    engines.get("reference").run_scene(params, run_dir, extra=files).check()
    rename = {"tx": "tqx", "ty": "tqy", "tz": "tqz"}
    return read_kernel_table(run_dir / "forces.txt", rename=rename)


def depth_of(data) -> float:
    """zhi - zlo of a data file's box."""
    for line in Path(data).read_text().splitlines():
        if line.rstrip().endswith("zlo zhi"):
            zlo, zhi = map(float, line.split()[:2])
            return zhi - zlo
    raise ValueError(f"{data}: no 'zlo zhi' line")


def read_kernel_table(path, rename=None):
    """A whitespace table of the kernel with a '# name name ... (note)' header, sorted by id."""
    lines = Path(path).read_text().splitlines()
    names = [l for l in lines if l.startswith("#")][-1].lstrip("#").split("(")[0].split()
    names = [(rename or {}).get(n, n) for n in names]
    rows = np.loadtxt(path, comments="#", ndmin=2)
    rows = rows[np.argsort(rows[:, names.index("id")])]
    return {n: rows[:, k] for k, n in enumerate(names)}
