# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The kernel carries only the terms the coefficients need, and the log names the variant chosen.
That each variant gives the forces of the independent model, on every engine, is
tests/engines/test_golden_contacts.py."""

import pytest

from analysis.lammps_files import write_sphere_data
from tests.plugin.decks import HEADER_2D
from tests.engines.pairs import BOX, pair_configurations, place

VARIANTS = {
    "full": (
        (1.0, 5.0, 5.0, 0.5),
        "LJ repulsion + normal damping + tangential friction and torque",
    ),
    "no_rotation": (
        (1.0, 5.0, 0.0, 0.5),
        "LJ repulsion + normal damping (no tangential force, no torque)",
    ),
    "frictionless": (
        (1.0, 5.0, 5.0, 0.0),
        "LJ repulsion + normal damping (no tangential force, no torque)",
    ),
    "undamped": (
        (1.0, 0.0, 5.0, 0.5),
        "LJ repulsion (no normal damping) + tangential friction and torque",
    ),
    "conservative": (
        (1.0, 0.0, 0.0, 0.0),
        "LJ repulsion (no normal damping) (no tangential force, no torque)",
    ),
}


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_variant_is_selected_and_logged(lammps, tmp_path, variant):
    coeffs, log_line = VARIANTS[variant]
    atoms, _ = place(pair_configurations(seed=3))
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    write_sphere_data(run_dir / "pairs.data", (0.0, BOX, 0.0, BOX), atoms, ntypes=2)
    res = lammps(
        HEADER_2D + "read_data pairs.data\npair_style gran/lj\n"
        f"pair_coeff * * {' '.join(map(str, coeffs))}\nrun 0\n",
        variables={"newton": "on"},
    ).check()
    assert f"Pair gran/lj variant: {log_line}" in res.stdout
