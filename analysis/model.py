# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The scene's rules of docs/model.md that the harness applies itself (the movie): where the base
is in its cycle, and the level a grain holds for a cycle."""

import math

import numpy as np


def base_phase(step, steps_per_cycle):
    """Phase of the base in cycles, in [0, 1): 0 at the base minimum."""
    return (step % steps_per_cycle) / steps_per_cycle


def base_height(phase, amplitude):
    """y_base = A (1 - cos 2 pi phase) (docs/model.md)."""
    return amplitude * (1.0 - math.cos(2.0 * math.pi * phase))


def levels_at_minimum(y, y0, dz):
    """The level each grain holds for a cycle: floor((y - y0)/dz) at the base minimum, clamped
    below at 0 (the rule of fix flow/strata and docs/model.md)."""
    return np.maximum(np.floor((np.asarray(y) - y0) / dz), 0).astype(int)
