# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Estimated cost of a scene point, grains x steps, and the wall time it implies on each engine:
the sweep runs the longest points first, gives each point a timeout and sizes its Slurm tasks
from it, and reproduce estimates the cost of --full from it."""

import math
import statistics

from analysis import engines
from analysis.parameters import SPECS, steps_per_cycle

# Steady-state grain-steps per second on one core (docs/performance.md, What a step costs: the
# kernel 3.3e7 to 4.1e7, LAMMPS 2.1e7 to 2.5e7 for h = 4 to 32), rounded down so that estimates
# err on the long side (a whole point also settles and keeps its books: docs/performance.md,
# What a point costs). Keyed by engine family: every plugin:YEAR host runs the same styles at
# the plugin's rate.
RATE = {"reference": 3.0e7, "launcher": 1.8e7, "plugin": 1.8e7}
# A grain-step of the 3D cell (spheres, walls, the base's rods) costs at most this many 2D
# grain-steps on either engine (docs/cell.md measures 2.1-3.0): rates are of 2D grain-steps.
CELL_COST = 3.0
# Seconds to start an engine and build the scene (LAMMPS parses the decks and loads the styles).
STARTUP = {"reference": 0.5, "launcher": 2.0, "plugin": 2.0}
# A point's run is timed at steady state when its integration took at least this long (seconds
# beyond the start-up): a shorter run measures the start-up, not the rate.
STEADY = 5.0
# A point may run SLACK times its estimate plus MARGIN seconds before its timeout stops it.
SLACK = 3.0
MARGIN = 60.0


def cell(values: dict) -> bool:
    """Whether the scene is the 3D cell of spheres (dimension 3, walls or periodic in depth; the
    slab is the 2D scene in the plane)."""
    return int(values.get("dimension", 2)) == 3 and values.get("cell", "walls") != "slab"


def grains(values: dict) -> int:
    """Grains of the scene: h rows of the unit grid across floor(width) (inputs/grains.lmp),
    and in the cell at max(1, floor(gap)) depths (docs/model.md, The cell in 3D)."""
    gap = float(values.get("gap", SPECS["gap"].default))
    depths = max(1, int(math.floor(gap))) if cell(values) else 1
    return int(values["h"]) * int(math.floor(float(values["width"]))) * depths


def steps(values: dict) -> int:
    """Time steps of the run: cycles, each a whole number of steps round(1 / (f dt))."""
    return int(values["cycles"]) * steps_per_cycle(values["f"], values["dt"])


def grain_steps(values: dict) -> float:
    return float(grains(values)) * steps(values)


def work(values: dict) -> float:
    """The point's grain-steps in 2D grain-steps: the cell's at CELL_COST each."""
    return grain_steps(values) * (CELL_COST if cell(values) else 1.0)


def seconds(values: dict, engine: engines.Engine, ranks: int = 1, rate: float = None) -> float:
    """Estimated wall time of one point on ranks MPI ranks: start-up plus its work (2D
    grain-steps) at `rate` per rank (the engine's steady-state rate unless a measured one is
    given)."""
    family = engine.family
    return STARTUP[family] + work(values) / ((rate or RATE[family]) * ranks)


def timeout(estimate: float) -> float:
    """The time a point of this estimate may run before it is stopped: SLACK x estimate +
    MARGIN (a point that has not ended by then hangs, or runs far slower than it should)."""
    return SLACK * estimate + MARGIN


def measured_rate(finished, engine: engines.Engine) -> float:
    """2D grain-steps per second per rank at steady state, from finished points [(values, ranks,
    wall_time)] on the engine: the median over the points whose integration, the wall time less
    the engine's start-up, took at least STEADY seconds (None if there is none)."""
    startup = STARTUP[engine.family]
    rates = [
        work(v) / (ranks * (wall - startup))
        for v, ranks, wall in finished
        if wall and wall - startup >= STEADY
    ]
    return statistics.median(rates) if rates else None
