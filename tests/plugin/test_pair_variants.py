# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The kernel carries only the terms the coefficients need: the log names the variant chosen,
and each specialised kernel still gives the forces of the independent model (no torque at all
when there is no tangential force)."""

import numpy as np
import pytest

from analysis.lammps_files import read_dump, write_sphere_data
from tests.engines import contact_model
from tests.plugin.decks import FORCE_DUMP, HEADER_2D
from tests.engines.pairs import BOX, pair_configurations, place

VARIANTS = {
    "full": ((1.0, 5.0, 5.0, 0.5), "LJ repulsion + normal damping + tangential friction and torque"),
    "no_rotation": ((1.0, 5.0, 0.0, 0.5), "LJ repulsion + normal damping (no tangential force, no torque)"),
    "frictionless": ((1.0, 5.0, 5.0, 0.0), "LJ repulsion + normal damping (no tangential force, no torque)"),
    "undamped": ((1.0, 0.0, 5.0, 0.5), "LJ repulsion (no normal damping) + tangential friction and torque"),
    "conservative": ((1.0, 0.0, 0.0, 0.0), "LJ repulsion (no normal damping) (no tangential force, no torque)"),
}


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_variant_is_selected_and_exact(lammps, tmp_path, variant):
    coeffs, log_line = VARIANTS[variant]
    configs = pair_configurations(seed=3)
    atoms, pairs = place(configs)
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    write_sphere_data(run_dir / "pairs.data", (0.0, BOX, 0.0, BOX), atoms, ntypes=2)
    res = lammps(HEADER_2D + "read_data pairs.data\npair_style gran/lj\n"
                 f"pair_coeff * * {' '.join(map(str, coeffs))}\nrun 0\n" + FORCE_DUMP,
                 variables={"newton": "on"}).check()
    assert f"Pair gran/lj kernel: {log_line}" in res.stdout
    got = read_dump(run_dir / "forces.dump")
    for k, (c, (xi, xj)) in enumerate(zip(configs, pairs)):
        fi, ti, tj = contact_model.contact(xi, xj, *c["v"], *c["w"], *c["d"], *coeffs)
        assert np.allclose([got["fx"][2 * k], got["fy"][2 * k]], fi, rtol=1e-10,
                           atol=1e-12 * np.linalg.norm(fi))
        assert np.isclose(got["tqz"][2 * k], ti, rtol=1e-10, atol=1e-12 * np.linalg.norm(fi))
    if "no tangential" in log_line:
        assert np.all(got["tqz"] == 0.0)
