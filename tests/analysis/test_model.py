# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The scene rules of analysis/model.py against docs/model.md: the level a grain holds is
floor((y - y0)/dz) at the base minimum, clamped at 0; the base's phase counts from its minimum and
its height is A (1 - cos 2 pi phase)."""

import numpy as np
import pytest

from analysis import model


def test_levels_at_minimum_floor_and_clamp():
    y = np.array([-0.3, 0.0, 1.19, 1.2, 5.0])
    assert model.levels_at_minimum(y, 0.0, 1.2).tolist() == [0, 0, 0, 1, 4]
    assert model.levels_at_minimum([2.5], 0.5, 1.0).tolist() == [2]


def test_base_phase_and_height():
    assert model.base_phase(400, 200) == 0.0
    assert model.base_phase(450, 200) == 0.25
    assert model.base_height(0.0, 1.0) == 0.0
    assert model.base_height(0.5, 1.0) == pytest.approx(2.0)
    assert model.base_height(0.25, 0.7) == pytest.approx(0.7)
