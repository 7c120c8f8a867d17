# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The faster LAMMPS path measures the physics of the independent kernel: on the f = 0.5 row of
Fig. 2 (h = 4, every s of its full grid) and at h = 10, s = 40 (Fig. 3), both engines run the
paper's protocol (1000 cycles, 100 discarded, 10 blocks) from one initial state, and their
overall flows agree within their combined block errors. A long test (pytest -m long): six
minutes on one core."""

import numpy as np
import pytest

from tests.reference.test_cross_check import compare_statistics

POINTS = [dict(f=0.5, s=s, h=4) for s in (5, 10, 15, 20, 25, 30, 35, 40, 45)]
POINTS.append(dict(f=0.5, s=40, h=10))
# collected over the parametrised runs: a test of the whole set after the last one
DEVIATIONS = {}


@pytest.mark.long
@pytest.mark.parametrize("point", POINTS, ids=[f"s{p['s']}_h{p['h']}" for p in POINTS])
def test_flow_agrees_with_the_kernel(tmp_path, point):
    """Each point within 3.5 combined errors (block errors understate the error where the
    layer keeps a memory of its packing; see test_cross_check.py)."""
    overall, _ = compare_statistics(tmp_path, point, cycles=1000, equilibrate=100)
    DEVIATIONS[(point["s"], point["h"])] = overall
    assert abs(overall) < 3.5


@pytest.mark.long
def test_deviations_are_errors_not_a_bias():
    """Over the points run above: the mean squared deviation is below 3 (1 if the block errors
    were exact; 3 has a chance of 1e-3 for ten honest points), and the deviations do not all
    have one sign, as a systematic difference between the engines would give."""
    if len(DEVIATIONS) < len(POINTS):
        pytest.skip("needs every point of test_flow_agrees_with_the_kernel in this session")
    z = np.array(list(DEVIATIONS.values()))
    print(f"deviations in sigma: {np.round(z, 2).tolist()}")
    assert np.mean(z**2) < 3.0
    assert 0 < np.sum(z > 0) < len(z)
