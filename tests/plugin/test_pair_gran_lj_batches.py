# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""gran/lj evaluates its contacts in batches (docs/performance.md, "The LAMMPS path"): a dense
packing with many more contacts than one batch holds gives the forces, torques and energy of the
independent model summed over every pair, from the style's own list and from LAMMPS's (newton on
and off), with one law for every type pair and with a law per type pair, and with LAMMPS's lists
longer than a batch; and a pair breaking overlap_limit or step_limit is named whether it
comes first or last in LAMMPS's spatially sorted order, i.e. in the first or in a later batch."""

import re

import numpy as np
import pytest

from analysis.lammps_files import read_dump, write_sphere_data
from tests.support import contact_model, hosts
from tests.support.decks import FORCE_DUMP, OWN_LIST, header
from tests.support.packing import HEIGHT, WIDTH, dense_packing

pytestmark = pytest.mark.parametrize("engine", hosts.MODES)

LAWS = {
    "one_law": {
        (1, 1): (1.0, 5.0, 5.0, 0.5),
        (1, 2): (1.0, 5.0, 5.0, 0.5),
        (2, 2): (1.0, 5.0, 5.0, 0.5),
    },
    # a cutoff of 16 (pair_coeff's optional 5th number) in LAMMPS's lists lists about 300 pairs
    # per atom, more than a batch: the batch grows to hold one atom's list
    "long_lists": {
        (1, 1): (1.0, 5.0, 5.0, 0.5, 16.0),
        (1, 2): (1.0, 5.0, 5.0, 0.5, 16.0),
        (2, 2): (1.0, 5.0, 5.0, 0.5, 16.0),
    },
    "law_per_type_pair": {
        (1, 1): (1.0, 5.0, 5.0, 0.5),
        (1, 2): (1.3, 4.0, 6.0, 0.4),
        (2, 2): (0.8, 2.0, 0.0, 0.5),
    },
}


def deck(law_of_types, style="gran/lj"):
    coeffs = "".join(
        f"pair_coeff {i} {j} {' '.join(map(str, law))}\n" for (i, j), law in law_of_types.items()
    )
    return (
        header(boundary="p f p")
        + f"read_data packing.data\npair_style {style}\n"
        + coeffs
        + "neigh_modify exclude type 2 2\nthermo_style custom step pe\nthermo_modify norm no\n"
        + "run 0\n"
        + 'print "PE $(pe:%.17g)"\n'
        + FORCE_DUMP
    )


def model(atoms, law_of_types):
    """Force and torque on every atom and the total energy, summed pair by pair over all pairs
    (x periodic, base-base excluded), and the number of contacts."""
    n = len(atoms)
    pos = np.array([[a["x"], a["y"]] for a in atoms])
    d = np.array([a["d"] for a in atoms])
    types = [a["type"] for a in atoms]
    force, torque, energy, contacts = np.zeros((n, 2)), np.zeros(n), 0.0, 0
    for i in range(n):
        dx = pos[i, 0] - pos[i + 1 :, 0]
        dx -= WIDTH * np.round(dx / WIDTH)
        dy = pos[i, 1] - pos[i + 1 :, 1]
        near = np.hypot(dx, dy) < contact_model.CUT * 0.5 * (d[i] + d[i + 1 :])
        for j in i + 1 + np.flatnonzero(near):
            if types[i] == 2 and types[j] == 2:
                continue
            law = law_of_types[tuple(sorted((types[i], types[j])))][:4]
            xj = pos[i] - (dx[j - i - 1], dy[j - i - 1])
            a, b = atoms[i], atoms[j]
            f, ti, tj = contact_model.contact(
                pos[i],
                xj,
                (a["vx"], a["vy"]),
                (b["vx"], b["vy"]),
                a["omega"],
                b["omega"],
                d[i],
                d[j],
                *law,
            )
            force[i] += f
            force[j] -= f
            torque[i] += ti
            torque[j] += tj
            energy += contact_model.energy(np.hypot(*(pos[i] - xj)), d[i], d[j], law[0])
            contacts += 1
    return force, torque, energy, contacts


# the style's own list (newton on only) and LAMMPS's
LISTS = [("on", "own"), ("on", "lammps"), ("off", "lammps")]


@pytest.mark.parametrize("newton,lists", LISTS)
@pytest.mark.parametrize("law", list(LAWS))
def test_dense_packing_matches_pair_by_pair_model(lammps, tmp_path, engine, newton, lists, law):
    (tmp_path / "run").mkdir()
    atoms = dense_packing(tmp_path / "run" / "packing.data")
    style = f"gran/lj neigh {lists}"
    res = lammps(deck(LAWS[law], style), variables={"newton": newton}, engine=engine).check()
    assert (OWN_LIST in res.stdout) == (lists == "own")
    got = read_dump(tmp_path / "run" / "forces.dump")
    force, torque, energy, contacts = model(atoms, LAWS[law])
    assert contacts > 1000, contacts  # several batches of 256 contacts
    scale = np.abs(force).max()
    f_got = np.column_stack([got["fx"], got["fy"]])
    assert np.abs(f_got - force).max() <= 1e-12 * scale * np.sqrt(contacts)
    assert np.abs(got["tqz"] - torque).max() <= 1e-12 * np.abs(torque).max() * np.sqrt(contacts)
    pe = float(re.search(r"^PE (\S+)", res.stdout, re.M).group(1))
    assert pe == pytest.approx(energy, rel=1e-12)
    if law == "long_lists" and lists == "lammps":
        listed = float(re.search(r"^Ave neighs/atom = (\S+)", res.stdout, re.M).group(1))
        assert listed > 256, listed


def with_offending_pair(atoms, where, limit):
    """The packing plus two grains, apart from it at its bottom or above its top, that break
    overlap_limit (0.6 sigma apart) or step_limit (approaching at 100, i.e. 0.5 per step)."""
    y = 0.2 if where == "bottom" else HEIGHT - 4.0
    gap, speed = (0.6, 0.0) if limit == "overlap" else (1.0, 50.0)
    n = len(atoms)
    extra = [
        dict(id=n + 1, type=1, d=1.0, x=10.0, y=y, vx=speed, vy=0.0, omega=0.0),
        dict(id=n + 2, type=1, d=1.0, x=10.0 + gap, y=y, vx=-speed, vy=0.0, omega=0.0),
    ]
    return atoms + extra, (n + 1, n + 2)


MESSAGES = {
    "overlap": r"\[overlap_limit\] Pair gran/lj: atoms (\d+) and (\d+) at distance 0\.6 ",
    "step": r"\[step_limit\] Pair gran/lj: atoms (\d+) and (\d+) approach or separate at normal "
    r"speed 100 ",
}


@pytest.mark.parametrize("limit", list(MESSAGES))
@pytest.mark.parametrize("where", ["bottom", "top"])
def test_offending_pair_is_named_from_any_batch(lammps, tmp_path, engine, where, limit):
    (tmp_path / "run").mkdir()
    atoms, pair = with_offending_pair(dense_packing(tmp_path / "packing.data"), where, limit)
    write_sphere_data(tmp_path / "run" / "packing.data", (0.0, WIDTH, 0.0, HEIGHT), atoms)
    res = lammps(deck(LAWS["one_law"]), variables={"newton": "on"}, engine=engine)
    assert res.returncode != 0
    m = re.search(MESSAGES[limit], res.output)
    assert m, res.output[-2000:]
    assert sorted(map(int, m.groups())) == list(pair)
