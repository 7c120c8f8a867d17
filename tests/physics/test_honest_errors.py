# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The errors analysis/uncertainty.py reports for one run of the kernel against the scatter of
independent runs (seeds): a run whose estimate is converged must report an error that agrees
with the seed-to-seed standard deviation within the sampling uncertainty of the ensemble;
a run that cannot must say it is not converged; where the runs' memory is longer than the runs
(take-off with narrow gaps), the replicas must report that they disagree. And near take-off the
value a target-error point reports (the live driver, analysis/replicas.py) must agree within its
error with one run ten times the protocol's length. A cheap point by default, the paper's
protocol at take-off and at a strong flow behind the `long` marker (docs/errors.md has the
tables)."""

import math
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from scipy import stats

from analysis import engines, precision, replicas, results, uncertainty


Z99 = stats.norm.ppf(0.995)  # a difference of two honest values: beyond this 1 time in 100
LONG_SEED = 101  # the long run's seed: none of the target point's replicas has it


def kernel():
    k = engines.get("reference")
    if k.missing():
        pytest.skip(k.missing())
    return k


def ensemble(tmp_path, params, cycles, floor, seeds=range(1, 9)):
    """settled_mean of the per-cycle series (one block per cycle) of one run per seed, two
    kernels at a time."""
    engine = kernel()

    def one(seed):
        out = tmp_path / f"seed{seed}"
        opts = dict(params, cycles=cycles, equilibrate=0, blocks=cycles, seed=seed, strata="no")
        engine.run_scene(opts, out).check()
        return uncertainty.settled_mean(results.Summary.load(out).block_values, floor=floor)

    with ThreadPoolExecutor(2) as pool:
        return list(pool.map(one, seeds))


def check_honest(est):
    """The converged runs' errors against their seed-to-seed scatter: the ratio std / rms error
    within the two-sided 99 % chi-square interval of that many runs (at least 4 are needed to
    judge), or, where the runs scatter more than that, the replica combination reports that they
    disagree and takes the point's error from their scatter. Every unconverged run says why."""
    for e in est:
        assert e.converged or e.reason
    good = [e for e in est if e.converged]
    comb = uncertainty.combine_replicas(est)
    print(
        f"{len(good)} of {len(est)} runs converged; "
        + ", ".join(f"{e.mean:+.5f} +- {e.error:.5f}" for e in est)
        + f"; combined {comb.value:+.5f} +- {comb.error:.5f} ({comb.reason or 'consistent'})"
    )
    if len(good) < 4:
        assert not comb.weighted  # the point's error then comes from the scatter
        return len(good), comb
    values = [e.mean for e in good]
    std = np.std(values, ddof=1)
    rms = math.sqrt(np.mean([e.error**2 for e in good]))
    dof = len(good) - 1
    lo, hi = (math.sqrt(stats.chi2.ppf(q, dof) / dof) for q in (0.005, 0.995))
    print(f"std / error = {std:.5f} / {rms:.5f} = {std / rms:.2f}, allowed [{lo:.2f}, {hi:.2f}]")
    assert std / rms >= lo  # errors overstated are no better than understated
    if std / rms > hi:
        assert not comb.consistent and "disagree" in comb.reason
        assert comb.error >= np.std([e.mean for e in est], ddof=1) / math.sqrt(len(est))
    return len(good), comb


def test_small_ensemble(tmp_path):
    """A thin, narrow layer that flows (h = 2, width 30, s = 20, f = 0.5): 300 cycles are many
    correlation times, so most runs converge and the check has teeth; 16 seeds (runs of a
    second or so) narrow its interval to [0.53, 1.51]."""
    est = ensemble(tmp_path, dict(h=2, width=30, s=20, f=0.5), 300, 50, seeds=range(1, 17))
    converged, _ = check_honest(est)
    assert converged >= 12


@pytest.mark.long
@pytest.mark.parametrize(
    "point",
    [dict(h=4, f=0.4, s=40), dict(h=4, f=0.4, s=20), dict(h=6, f=0.6, s=20)],
    ids=["take-off-narrow-gaps", "take-off", "strong-flow"],
)
def test_paper_protocol_ensembles(tmp_path, point):
    check_honest(ensemble(tmp_path, dict(point, width=90), cycles=1000, floor=uncertainty.FLOOR))


def long_run(engine, params, protocol, out):
    """The settled_mean of one run (LONG_SEED) of the protocol's parameters whose cycles after the
    floor are whole protocols' measured parts, eleven times the protocol's cycles or more, so
    that ten times are left should the data choose a later start than the floor."""
    floor = protocol["equilibrate"]
    times = math.ceil(11 * protocol["cycles"] / (protocol["cycles"] - floor))
    cycles = floor + times * (protocol["cycles"] - floor)
    run = dict(params, cycles=cycles, equilibrate=floor, blocks=times * protocol["blocks"])
    engine.run_scene(dict(run, seed=LONG_SEED, strata="no"), out, screen=False).check()
    series = replicas.series_of(results.Summary.load(out))
    return uncertainty.settled_mean(series.flow, floor=floor)


def target_against_long(tmp_path, params, protocol, target):
    """A target-error point of the protocol's parameters (params with cycles, equilibrate,
    blocks) run by the live driver, its replicas side by side as a sweep runs them, then one
    run ten times longer (long_run): the point's record, the long run's estimate, and their
    difference over the combined error. The two are independent (other seeds), so for honest
    values the difference is within Z99 combined errors but 1 time in 100."""
    engine = kernel()
    plan = replicas.Plan(target=target)
    point = replicas.PointRun(engine, dict(params, **protocol), tmp_path / "target", plan)
    point.start()
    while not point.poll():
        time.sleep(0.2)
    rec = point.result()
    est = long_run(engine, params, protocol, tmp_path / "long")
    z = (rec["flow"] - est.mean) / math.hypot(rec["err"], est.error)
    print(
        f"target point: {rec['flow']:+.5f} +- {rec['err']:.5f} ({rec['stopped_by']}, "
        f"{rec['replicas']} replicas, {rec['cycles_used']} cycles, flag '{rec['flag']}'); "
        f"long run: {est.mean:+.5f} +- {est.error:.5f} over {est.n} cycles after {est.start} "
        f"(converged {est.converged} {est.reason}); difference {z:+.2f} combined errors"
    )
    assert rec["stopped_by"] == "target" and rec["converged"] and rec["err"] <= target.error
    assert est.converged and est.n >= 10 * protocol["cycles"]
    assert abs(z) <= Z99
    return rec, est, z


def test_near_take_off_a_target_point_agrees_with_a_run_ten_times_longer(tmp_path):
    """A thin, narrow layer just above its take-off (h = 2, width 30, s = 20, f = 0.45: no flow
    at 0.4), a short protocol (300 cycles, 50 discarded): the target point (error 0.003, at most
    900 cycles per replica) against one run of 3500 cycles after the 50 (3000 measured at
    least)."""
    protocol = dict(cycles=300, equilibrate=50, blocks=10)
    target = precision.Target(0.003, max_cycles=900)
    target_against_long(tmp_path, dict(h=2, width=30, s=20, f=0.45), protocol, target)


@pytest.mark.long
def test_at_take_off_a_target_point_agrees_with_a_run_ten_times_the_papers_protocol(tmp_path):
    """h = 4, f = 0.4, s = 20, width 90 at the paper's protocol (1000 cycles, 100 discarded),
    target 0.0065 (half the contour interval), against one run of 11 700 cycles after the 100
    (10 000 measured at least)."""
    protocol = dict(cycles=1000, equilibrate=100, blocks=10)
    target = precision.Target(precision.REFERENCE_ERROR)
    target_against_long(tmp_path, dict(h=4, f=0.4, s=20, width=90), protocol, target)
