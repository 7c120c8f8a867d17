# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The target rule of analysis/precision.py on real kernel series: one run per seed of a point,
each to the cap, and the rule replayed (precision.replay, the live driver's rule on the heads of
the series) on disjoint sets of those seeds. Each set's value is set against the seeds it did not
use (their series to the cap, combined): if the errors the rule stops at are honest,
z = (value - rest) / sqrt(error^2 + rest error^2) is a standard normal, so the rms of z lies in
its chi-square interval; every stopping error is at most the target; and the cost is what the
sets ran. A thin layer by default; take-off with narrow gaps (a memory of hundreds of cycles) and
a strong flow at the paper's width behind `long` (docs/errors.md has the numbers)."""

import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
import pytest
from scipy import stats

from analysis import engines, precision, replicas, results


def record(tmp_path, params, cap, floor, seeds):
    """The precision.Series of one kernel run per seed, each of `cap` cycles, two at a time."""
    kernel = engines.get("reference")
    if kernel.missing():
        pytest.skip(kernel.missing())
    blocks = (cap - floor) // precision.BLOCK_CYCLES

    def one(seed):
        out = tmp_path / f"seed{seed}"
        opts = dict(params, cycles=cap, equilibrate=floor, blocks=blocks, seed=seed, strata="no")
        kernel.run_scene(opts, out, screen=False).check()
        return replicas.series_of(results.Summary.load(out))

    with ThreadPoolExecutor(2) as pool:
        return list(pool.map(one, seeds))


@dataclass(frozen=True)
class Stop:
    """One replay: the value and error the rule stopped at, how (target, cap), the replicas and
    cycles it ran, and the combination of the seeds it did not use (at the cap)."""

    value: float
    error: float
    stopped_by: str
    replicas: int
    cycles: int
    rest: float
    rest_error: float

    @property
    def z(self) -> float:
        return (self.value - self.rest) / math.hypot(self.error, self.rest_error)


def replays(pool, target, floor, orders):
    """The rule replayed on disjoint sets of the recorded series: for each order (a permutation
    of the seeds) set after set from its start, each taking from the order as many seeds as the
    rule asks for, while target.replicas unused seeds are left to start one (a set that asks for
    more than are left wraps round to the order's first seeds). A set is judged only if at least
    target.replicas seeds are left out of it. Returns [[Stop, ...] per order]."""
    full = [precision.run_estimate(series, floor) for series in pool]
    out = []
    for order in orders:
        stops, i = [], 0
        while i + target.replicas <= len(order):
            chosen = list(order[i:]) + list(order[:i])
            r = precision.replay([pool[k] for k in chosen], target, floor)
            used = set(chosen[: len(r.lengths)])
            i += len(r.lengths)
            if len(pool) - len(used) < target.replicas:
                continue  # too few seeds left out to judge this set by
            rest = precision.combine(full[k] for k in order if k not in used).overall
            c = r.point.overall
            stops.append(
                Stop(
                    c.value,
                    c.error,
                    r.stopped_by,
                    len(r.lengths),
                    sum(r.lengths),
                    rest.value,
                    rest.error,
                )
            )
        out.append(stops)
    return out


def check_rule(pool, target, floor, orders=40, seed=1):
    """Replays on `orders` random orders of the pool; asserts the stopping errors at most the
    target and the rms of z within the two-sided 99 % chi-square interval of m standard normals,
    m the number of disjoint sets of one order (the fewest over the orders). The rms over all the
    orders has the mean square of one order's and a smaller spread (the orders share seeds), so
    that interval is the conservative one. Returns the stops."""
    rng = np.random.default_rng(seed)
    sets = replays(pool, target, floor, [rng.permutation(len(pool)) for _ in range(orders)])
    stops = [s for per in sets for s in per]
    m = min(len(per) for per in sets)
    assert m >= 2, f"an order holds {m} judged sets: too few seeds for target {target.error:g}"
    z = np.array([s.z for s in stops])
    rms = math.sqrt(np.mean(z**2))
    lo, hi = (math.sqrt(stats.chi2.ppf(q, m) / m) for q in (0.005, 0.995))
    cycles = np.array([s.cycles for s in stops])
    used = np.array([s.replicas for s in stops])
    print(
        f"target {target.error:g}, cap {target.max_cycles}: {len(stops)} replays ({m} disjoint "
        f"sets of {len(pool)} seeds per order); stopped by "
        + ", ".join(f"{w} {sum(s.stopped_by == w for s in stops)}" for w in ("target", "cap"))
        + f"; error median {np.median([s.error for s in stops]):.5f}, max "
        f"{max(s.error for s in stops):.5f}; rest error median "
        f"{np.median([s.rest_error for s in stops]):.5f}; value mean "
        f"{np.mean([s.value for s in stops]):+.5f}, rest {np.mean([s.rest for s in stops]):+.5f}"
    )
    print(
        f"rms z {rms:.3f}, allowed [{lo:.3f}, {hi:.3f}]; |z| > 2.58 in "
        f"{np.mean(np.abs(z) > 2.576):.1%}; cycles per replay median {np.median(cycles):.0f} "
        f"(range {cycles.min()}-{cycles.max()}), replicas median {np.median(used):.0f} "
        f"(range {used.min()}-{used.max()})"
    )
    for s in stops:
        assert s.stopped_by == "target" and s.error <= target.error, s
    assert lo <= rms <= hi, (rms, lo, hi)
    return stops


def test_on_a_thin_layer_the_rule_stops_at_honest_errors(tmp_path):
    """h = 2, width 30, s = 20, f = 0.5 (the small ensemble of test_honest_errors.py), 16 seeds
    of 650 cycles (one run's error at the cap is 0.007, the seeds' scatter 0.008): target 0.006
    takes 4 to 9 replicas, continued or added, so an order holds 2 or 3 disjoint sets and the
    interval is wide ([0.07, 2.30]); the long cases are the sharper test."""
    floor = 50
    pool = record(tmp_path, dict(h=2, width=30, s=20, f=0.5), 650, floor, range(1, 17))
    check_rule(pool, precision.Target(0.006, max_cycles=650), floor, orders=20)


@pytest.mark.long
@pytest.mark.parametrize(
    "point, target, seeds, cap",
    [
        (dict(h=4, f=0.4, s=40), 0.001, 24, 2500),
        (dict(h=4, f=0.4, s=40), 0.0065, 40, 3000),
        (dict(h=6, f=0.6, s=20), 0.004, 16, 2000),
    ],
    ids=["take-off-narrow-gaps", "take-off-narrow-gaps-figures-target", "strong-flow"],
)
def test_at_the_papers_width_the_rule_stops_at_honest_errors(tmp_path, point, target, seeds, cap):
    """Width 90, the paper's discard (100 cycles)."""
    floor = 100
    pool = record(tmp_path, dict(point, width=90), cap, floor, range(1, seeds + 1))
    check_rule(pool, precision.Target(target, max_cycles=cap), floor)
