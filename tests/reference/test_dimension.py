# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""--dimension 3: the kernel's scene is 2D, so in 3D it only writes the contacts of a data file
through the 3D law (--from_data, --steps 0, --dump_forces); anything else is refused before a
file is touched, naming the option that is missing or does not fit, and a bad file is an error
naming it."""

import numpy as np
import pytest

from analysis.lammps_files import write_sphere_data
from tests.reference import kernel
from tests.support import contact_model


def refused(tmp_path, **options):
    out = tmp_path / "out"
    res = kernel.run(out, timeout=20, cwd=tmp_path, **options)
    assert res.returncode == 2, (res.returncode, res.stdout[-500:], res.stderr[-500:])
    assert not out.exists() and not (tmp_path / "forces.txt").exists()
    return res.stderr


@pytest.fixture
def pair(tmp_path):
    """Two spheres in contact along a slanted direction, spinning about x and y."""
    atoms = [
        dict(id=1, type=1, d=1.0, x=5.0, y=5.0, z=5.0, vx=0.3, vy=-0.2, vz=0.1, omega=(1, 0, 0)),
        dict(id=2, type=1, d=0.9, x=5.5, y=5.4, z=5.5, vz=-0.4, omega=(0, 2, 0.5)),
    ]
    write_sphere_data(tmp_path / "pair.data", (0, 10, 0, 10), atoms, zbox=(0, 10))
    return atoms


GOOD = dict(dimension=3, from_data="pair.data", steps=0, dump_forces="forces.txt")


@pytest.mark.parametrize(
    "drop, message",
    [
        ("from_data", "needs --from_data"),
        ("steps", "needs --steps 0"),
        ("dump_forces", "needs --dump_forces"),
    ],
)
def test_what_3d_needs_is_named(tmp_path, pair, drop, message):
    options = {k: v for k, v in GOOD.items() if k != drop}
    stderr = refused(tmp_path, **options)
    assert f"option --dimension: value '3' {message}: the kernel's scene is 2D" in stderr, stderr


def test_a_run_of_steps_in_3d_is_refused(tmp_path, pair):
    stderr = refused(tmp_path, **GOOD | dict(steps=10))
    assert "option --dimension: value '3' needs --steps 0" in stderr


@pytest.mark.parametrize(
    "option, value", [("trajectory", "t.txt"), ("write_data", "w.data"), ("image", "yes")]
)
def test_outputs_of_the_2d_scene_are_refused_in_3d(tmp_path, pair, option, value):
    stderr = refused(tmp_path, **GOOD | {option: value})
    assert f"option --dimension: value '3' does not take --{option}" in stderr, stderr


def test_other_dimensions_are_refused(tmp_path):
    stderr = refused(tmp_path, dimension=1)
    assert "option --dimension: value '1' is not a known choice; allowed: 2 | 3" in stderr, stderr


def test_the_3d_contacts_of_a_file_are_the_law_s(tmp_path, pair):
    res = kernel.run(tmp_path / "out", timeout=20, cwd=tmp_path, **GOOD)
    assert res.returncode == 0, res.stderr
    rows = np.loadtxt(tmp_path / "forces.txt", comments="#")
    a, b = pair
    position = [np.array([x["x"], x["y"], x["z"]]) for x in pair]
    velocity = [np.array([x.get(k, 0.0) for k in ("vx", "vy", "vz")]) for x in pair]
    f, ti, tj = contact_model.contact3d(
        *position, *velocity, a["omega"], b["omega"], a["d"], b["d"], 1.0, 5.0, 5.0, 0.5
    )
    assert np.linalg.norm(ti) > 0.1 and np.linalg.norm(ti - ti @ f * f / (f @ f)) > 0.01
    np.testing.assert_allclose(rows[0, 1:4], f, rtol=1e-12)
    np.testing.assert_allclose(rows[1, 1:4], -f, rtol=1e-12)
    np.testing.assert_allclose(rows[0, 4:7], ti, rtol=1e-12)
    np.testing.assert_allclose(rows[1, 4:7], tj, rtol=1e-12)


def test_a_missing_data_file_is_named(tmp_path):
    res = kernel.run(tmp_path / "out", timeout=20, cwd=tmp_path, **GOOD)
    assert res.returncode != 0 and "pair.data" in res.stderr, res.stderr
    assert not (tmp_path / "forces.txt").exists()
