# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The case families of the stability suite, one class each, by the name a Case gives."""

from analysis.stability.families.creep import Creep
from analysis.stability.families.energy import Energy
from analysis.stability.families.impact import Impact
from analysis.stability.families.scene import Scene

FAMILIES = {f.name: f for f in (Scene, Energy, Impact, Creep)}


def for_case(case, engine, settings, log=print):
    """The family object that builds, runs and judges the runs of case on an engines.Engine."""
    return FAMILIES[case.family](case, engine, settings, log)
