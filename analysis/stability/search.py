# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The dt search of one case: the ladder of time steps, the bracket [largest stable, smallest
unstable], bisection in log dt, and the verdicts (largest stable dt, safe dt, error order)."""

import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from analysis import parameters
from analysis.stability import families

SAFETY = 0.5  # safe dt <= SAFETY x largest stable dt
PAPER_DT = parameters.defaults()["dt"]  # the error reported beside the limit is at the paper's dt


@dataclass
class CaseResult:
    case: object
    family: object
    points: list
    dt_stable: float = float("nan")  # largest stable dt with every smaller one stable
    dt_unstable: float = float("nan")  # smallest unstable dt above it
    error_at_0005: float = float("nan")
    status_at_0005: str = ""
    safe_dt: float = float("nan")
    order: float = float("nan")  # log-log slope of the error below SAFETY dt_stable
    predictions: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    baseline_point: object = None  # the RunPoint of the case's baseline run, if it has one

    @property
    def tolerance(self):
        return self.family.tolerance


def run_case(case, engine, out, settings, jobs=1, dts=None, log=print):
    """Runs one case on one engines.Engine into out/CASE: the ladder (jobs runs side by side),
    then settings.refine bisection steps. Returns its CaseResult."""
    family = families.for_case(case, engine, settings, log)
    case_dir = Path(out) / case.name
    case_dir.mkdir(parents=True, exist_ok=True)
    dts = tuple(sorted(dts or case.dts))
    family.prepare(case_dir, dts)

    def run(dt, role="ladder"):
        run_dir = case_dir / f"dt_{dt:.6g}"
        point = family.run_point(dt, run_dir)
        point.role = role
        if not point.stable and point.summary_claims_success:
            log(
                f"  WARNING {case.name} dt {dt:g}: the run stopped ({point.message}) but "
                f"{run_dir}/summary.json claims success"
            )
        return point

    if jobs > 1:
        with ThreadPoolExecutor(jobs) as pool:
            points = list(pool.map(run, dts))
    else:
        points = [run(dt) for dt in dts]
    for _ in range(settings.refine):
        lo, hi = bracket(points)
        if not (math.isfinite(lo) and math.isfinite(hi)):
            break
        dt = math.sqrt(lo * hi)
        used = family.dt_used(dt)
        if any(abs(q.dt_used - used) <= 1e-12 * used for q in points):
            break  # the rounding of dt gives a step already run
        points.append(run(dt, "bisection"))
    return verdict(case, family, points)


def bracket(points):
    """(largest stable dt with every smaller tried dt stable, smallest unstable dt above it);
    runs that failed for another reason (error, timeout) say nothing either way."""
    pts = sorted(
        (p for p in points if p.status in ("ok", "unstable", "diverged", "crashed")),
        key=lambda p: p.dt_used,
    )
    stable = float("nan")
    for p in pts:
        if not p.stable:
            return stable, p.dt_used
        stable = p.dt_used
    return stable, float("nan")


def verdict(case, family, points):
    """The case's result from its runs: the bracket, the error at the paper's dt, the safe dt
    (largest tested dt within the tolerance, every smaller one stable, at most SAFETY x the
    largest stable dt), the order of the error there, the predictions and the engine defects."""
    pts = sorted(points, key=lambda p: p.dt_used)
    r = CaseResult(case, family, pts)
    r.dt_stable, r.dt_unstable = bracket(pts)
    at = [p for p in pts if abs(p.dt - PAPER_DT) < 1e-12 and p.role == "ladder"]
    if at:
        r.error_at_0005, r.status_at_0005 = at[0].error, at[0].status
    ok = [
        p
        for p in pts
        if p.stable
        and np.isfinite(p.error)
        and (not math.isfinite(r.dt_stable) or p.dt_used <= r.dt_stable * (1 + 1e-12))
    ]
    safe = [
        p
        for p in ok
        if p.error <= family.tolerance and p.dt_used <= SAFETY * r.dt_stable * (1 + 1e-9)
    ]
    if safe:
        r.safe_dt = max(p.dt_used for p in safe)
    fit = [p for p in ok if p.dt_used <= SAFETY * r.dt_stable * (1 + 1e-9) and p.error > 0]
    if math.isnan(r.dt_stable):
        fit = []
    if len(fit) >= 2:
        r.order = float(
            np.polyfit(np.log([p.dt_used for p in fit]), np.log([p.error for p in fit]), 1)[0]
        )
    r.predictions = family.predictions()
    r.baseline_point = family.baseline_point
    for p in pts:
        if not p.stable and p.summary_claims_success:
            r.notes.append(f"dt {p.dt_used:.6g}: run stopped but summary.json claims success")
        if p.status == "diverged":
            r.notes.append(f"dt {p.dt_used:.6g}: engine finished a diverged run: {p.message}")
    return r
