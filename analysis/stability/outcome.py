# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""One run of the suite (a RunPoint): how the engine ended it, in the suite's words, and the
verdict that a run the engine finished is garbage after all ('diverged')."""

from dataclasses import dataclass

# the role and the directory name of a case's baseline run in the suite's outputs (CASE.csv,
# summary.json, CASE/reference/)
BASELINE = "reference"

# engines.Ending.kind -> (status, stop_reason); "killed" gets the signal as its reason
ENDINGS = {
    "finished": ("ok", ""),
    "step_limit": ("unstable", "step"),
    "overlap_limit": ("unstable", "overlap"),
    "non_finite": ("unstable", "nan"),
    "lost_grains": ("unstable", "lost"),
    "error": ("error", "other"),
    "killed": ("crashed", "signal"),
    "timeout": ("timeout", "other"),
}


@dataclass
class RunPoint:
    case: str
    dt: float  # requested
    dt_used: float
    status: str = "ok"  # ok | unstable | diverged | crashed | error | timeout
    exit_code: int = 0
    stop_reason: str = ""  # step | overlap | nan | lost | signal N | other | not_stopped
    message: str = ""
    error: float = float("nan")
    error2: float = float("nan")
    wall_time: float = 0.0
    summary_claims_success: bool = False
    role: str = "ladder"  # ladder | bisection | BASELINE
    run_dir: str = ""

    @property
    def stable(self):
        return self.status == "ok"

    @property
    def finished(self):
        """The engine finished the run: its results are to be judged, not its stop."""
        return self.exit_code == 0

    def diverged(self, why):
        """A run the engine finished whose results are garbage: it should have stopped it."""
        self.status, self.stop_reason, self.message = "diverged", "not_stopped", why


def record_ending(point, run):
    """Fills status, exit code, reason, message, wall time and whether its summary.json claims
    success from an engines.Run."""
    ending = run.ending
    point.wall_time = run.wall_time
    point.exit_code = run.returncode
    point.summary_claims_success = summary_claims_success(run)
    point.status, point.stop_reason = ENDINGS[ending.kind]
    point.message = ending.message
    if ending.kind == "killed":
        point.stop_reason = f"signal {-run.returncode}"
        point.message += " (a crash, not a stop)"


def summary_claims_success(run):
    """Does the run's summary.json (if any) say the run completed?"""
    try:
        summary = run.summary()
    except ValueError:
        return False
    return summary is not None and summary.finished
