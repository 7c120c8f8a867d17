# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The kinds of case of the stability suite, one class each, by the name a Case gives."""

from analysis.stability.kinds.creep import Creep
from analysis.stability.kinds.energy import Energy
from analysis.stability.kinds.impact import Impact
from analysis.stability.kinds.scene import Scene

KINDS = {k.name: k for k in (Scene, Energy, Impact, Creep)}


def for_case(case, engine, settings, log=print):
    """The kind object that builds, runs and judges the runs of case on engine."""
    return KINDS[case.kind](case, engine, settings, log)
