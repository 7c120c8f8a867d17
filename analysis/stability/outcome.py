# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""One run of the suite (a RunPoint): how the engine ended it, and the verdict that a finished
run is garbage after all ('diverged')."""

import json
import re
from dataclasses import dataclass
from pathlib import Path


@dataclass
class RunPoint:
    case: str
    dt: float                     # requested
    dt_used: float
    status: str = "ok"            # ok | unstable | diverged | crashed | error | timeout
    exit_code: int = 0
    stop_reason: str = ""         # step | overlap | nan | lost | unstable | silent | other | not_stopped
    message: str = ""
    error: float = float("nan")
    error2: float = float("nan")
    wall_time: float = 0.0
    summary_claims_success: bool = False
    role: str = "ladder"          # ladder | bisection | reference
    run_dir: str = ""

    @property
    def stable(self):
        return self.status == "ok"

    @property
    def finished(self):
        """The engine exited normally: its results are to be judged, not its stop."""
        return self.exit_code == 0

    def diverged(self, why):
        """A run the engine finished whose results are garbage: it should have stopped it."""
        self.status, self.stop_reason, self.message = "diverged", "not_stopped", why


_LOCATION = re.compile(r"\s*\((?:/|src/)[^()]*:\d+\)\s*$")


def stop_message(text):
    """The engine's own account of why it stopped: the first ERROR line (LAMMPS) or the
    sawtooth-ref diagnostic, without the source location; '' if there is none."""
    lines = text.splitlines()
    for line in lines:
        if line.startswith("ERROR"):
            return _LOCATION.sub("", line).strip()
    for line in lines:
        if line.startswith("sawtooth-ref:") and ("UNSTABLE" in line or "error" in line):
            return line.strip()
    return ""


# the machine-readable tags both engines put first in their stop messages ("[step_limit] ...")
STOP_TAGS = {"step_limit": "step", "overlap_limit": "overlap", "non_finite": "nan",
             "lost_grains": "lost"}
_TAG = re.compile(r"\[(\w+)\]")


def stop_reason(message, exit_code, engine):
    tag = _TAG.search(message)
    if tag and tag.group(1) in STOP_TAGS:
        return STOP_TAGS[tag.group(1)]
    # LAMMPS's own errors carry no tag
    m = message.lower()
    if "step_limit" in m or "not resolved" in m:
        return "step"
    if "overlap" in m or "closer than" in m:
        return "overlap"
    if "nan" in m or "not finite" in m or "non-finite" in m or "inf" in m.split():
        return "nan"
    if "lost" in m or "escaped" in m or "left the box" in m:
        return "lost"
    if "unstable" in m or (engine == "reference" and exit_code == 3):
        return "unstable"
    return "other"


def record_ending(point, res, engine):
    """Fills status, exit code, reason and message from a finished engine process. A run
    aborted through MPI_ABORT (LAMMPS error->one, raised on one rank during the run: the pair
    style's overlap/NaN check, the fix's NaN check) without any ERROR line is recorded as
    unstable with reason 'silent': the engine stopped but did not say why."""
    point.wall_time = res.wall_time
    point.summary_claims_success = summary_claims_success(res.cwd)
    point.exit_code = res.returncode
    if res.returncode == 0:
        return
    point.message = stop_message(res.output)
    log = Path(res.cwd) / "log.lammps"
    if not point.message and log.exists():
        point.message = stop_message(log.read_text(errors="replace"))
    if point.message:
        point.stop_reason = stop_reason(point.message, res.returncode, engine)
        point.status = "unstable" if point.stop_reason != "other" else "error"
    elif res.returncode < 0 and "timeout after" not in res.output:
        point.status, point.stop_reason = "crashed", f"signal {-res.returncode}"
        point.message = f"killed by signal {-res.returncode} (a crash, not a stop)"
    elif "MPI_ABORT was invoked" in res.output:
        point.status, point.stop_reason = "unstable", "silent"
        point.message = (f"exit {res.returncode} through MPI_ABORT without an ERROR line "
                         "on screen or in log.lammps")
    else:
        tail = [l for l in res.output.splitlines() if l.strip()][-1:] or [""]
        point.status, point.stop_reason = "error", "other"
        point.message = f"exit {res.returncode} without an ERROR line; last output: {tail[0][:200]}"
    if res.returncode == -9 and "timeout after" in res.output:
        point.status, point.stop_reason = "timeout", "other"


def summary_claims_success(run_dir):
    """Does a summary.json in run_dir say the run completed?"""
    f = Path(run_dir) / "summary.json"
    if not f.exists():
        return False
    try:
        d = json.loads(f.read_text())
    except (ValueError, OSError):
        return False
    if "finished" in d:
        return bool(d["finished"])
    return d.get("blocks_done") is not None and d.get("blocks_done") == d.get("blocks")
