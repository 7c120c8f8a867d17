# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""What every case family provides to the dt search: how a requested dt becomes the step that
runs, the baseline its runs are judged against, one run judged, and the predicted limits."""

import shutil
from pathlib import Path

from analysis import engines
from analysis.stability.outcome import RunPoint

DECKS = engines.INPUTS / "stability"  # the suite's own decks, beside the scene's


def fresh(run_dir):
    """An empty run directory."""
    run_dir = Path(run_dir)
    if run_dir.exists():
        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True)
    return run_dir


class Family:
    """One case of one family on one engine (an engines.Engine). Subclasses set `name`,
    `tolerance` (of the error, for the safe dt) and `measure` (what the error is), and implement
    run_point."""

    name = ""
    tolerance = float("nan")
    measure = ""

    def __init__(self, case, engine, settings, log=print):
        self.case, self.engine, self.settings, self.log = case, engine, settings, log
        self.baseline_point = None  # a run of the case's own, reported beside the ladder

    def dt_used(self, dt):
        """The step a requested dt becomes."""
        return dt

    def prepare(self, case_dir, dts):
        """Computes or runs, once per case, what its runs are compared with."""

    def point(self, dt, run_dir):
        return RunPoint(self.case.name, dt, self.dt_used(dt), run_dir=str(run_dir))

    def run_point(self, dt, run_dir):
        """One run at the requested dt in run_dir, judged: a RunPoint."""
        raise NotImplementedError

    def predictions(self):
        """Predicted stability limits of dt, by name."""
        return {}
