# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Estimated cost of a scene point, grains x steps, and the wall time it implies on each engine:
the sweep runs the longest points first and sizes its Slurm tasks and time limits from it."""

import math
import statistics

from analysis import engines
from analysis.parameters import steps_per_cycle

# Grain-steps per second on one core (README, Performance: kernel 1.8e7 to 2.7e7, LAMMPS
# 4.5e6 to 8.2e6 on this machine), rounded down so that estimates err on the long side. Keyed by
# engine family: every plugin:YEAR host runs the same styles at the plugin's rate.
RATE = {"reference": 1.5e7, "launcher": 4.5e6, "plugin": 4.5e6}
# Seconds to start an engine and build the scene (LAMMPS parses the decks and loads the styles).
STARTUP = {"reference": 0.5, "launcher": 2.0, "plugin": 2.0}


def grains(values: dict) -> int:
    """Grains of the scene: h rows of the unit grid across floor(width) (inputs/grains.lmp)."""
    return int(values["h"]) * int(math.floor(float(values["width"])))


def steps(values: dict) -> int:
    """Time steps of the run: cycles, each a whole number of steps round(1 / (f dt))."""
    return int(values["cycles"]) * steps_per_cycle(values["f"], values["dt"])


def grain_steps(values: dict) -> float:
    return float(grains(values)) * steps(values)


def seconds(values: dict, engine: engines.Engine, ranks: int = 1, rate: float = None) -> float:
    """Estimated wall time of one point on ranks MPI ranks: start-up plus grain-steps at `rate`
    per rank (the engine's default rate unless a measured one is given)."""
    family = engine.family
    return STARTUP[family] + grain_steps(values) / ((rate or RATE[family]) * ranks)


def measured_rate(finished) -> float:
    """Grain-steps per second per rank from finished points, [(values, ranks, wall_time)]: the
    median over points whose run took long enough to measure (None if there is none)."""
    rates = [
        grain_steps(v) * 1.0 / (ranks * wall) for v, ranks, wall in finished if wall and wall > 5.0
    ]
    return statistics.median(rates) if rates else None
