# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""analysis/uncertainty.py against independent expectations: AR(1) series with their analytic
autocorrelation time and variance of the mean, white noise, steps and drifts, ratio estimators
against a Monte-Carlo truth, replica sets drawn with known scatter (all seeded)."""

import math
import warnings

import numpy as np
import pytest
from scipy import signal

from analysis import uncertainty as u


def ar1(phi, n, m, seed):
    """m independent stationary AR(1) series of length n, x_t = phi x_(t-1) + e_t, unit noise."""
    rng = np.random.default_rng(seed)
    e = rng.standard_normal((m, n))
    e[:, 0] /= math.sqrt(1.0 - phi**2)  # the first sample from the stationary distribution
    zi = np.zeros((m, 1))
    return signal.lfilter([1.0], [1.0, -phi], e, axis=1, zi=zi)[0]


def ar1_tau(phi):
    """The integrated autocorrelation time of AR(1): 1 + 2 sum phi^t = (1 + phi) / (1 - phi)."""
    return (1.0 + phi) / (1.0 - phi)


def ar1_mean_sd(phi, n):
    """The exact standard deviation of the mean of n samples of AR(1) with unit noise."""
    var = 1.0 / (1.0 - phi**2)
    k = np.arange(1, n)
    return math.sqrt(var / n * (1.0 + 2.0 * np.sum((1.0 - k / n) * phi**k)))


def estimates(x, fn=u.mean_error):
    return [fn(row) for row in x]


@pytest.mark.parametrize("phi", [0.0, 0.8, 0.95])
def test_ar1_long_series_errors_agree_with_the_analytic_error_of_the_mean(phi):
    tau = ar1_tau(phi)
    n = int(300 * tau)  # many correlation times: every estimate should be converged
    m = 300
    x = ar1(phi, n, m, seed=int(phi * 100) + 1)
    est = estimates(x)
    truth = ar1_mean_sd(phi, n)
    realised = x.mean(axis=1).std(ddof=1)
    # the simulation itself: realised scatter of the means against the analytic one
    assert abs(realised / truth - 1.0) < 3.0 / math.sqrt(2 * (m - 1))
    errors = np.array([e.error for e in est])
    # the reported error against the exact one: the rms over realisations (sampling 1-2 %)
    # within 8 % (the windowed estimator's remaining bias is a few %)
    assert abs(math.sqrt(np.mean(errors**2)) / truth - 1.0) < 0.08
    assert abs(np.mean([e.tau for e in est]) / tau - 1.0) < 0.1
    assert np.mean([e.converged for e in est]) >= 0.95
    # coverage: the true mean (0) within one reported error in 68 % of the realisations
    inside = np.mean(np.abs(x.mean(axis=1)) < errors)
    assert abs(inside - 0.683) < 3.0 * math.sqrt(0.683 * 0.317 / m) + 0.03
    # the error of the error: the reported one against the realised spread of the errors
    assert 0.6 < np.std(errors) / np.mean([e.error_error for e in est]) < 1.6


@pytest.mark.parametrize("lengths", [3, 10])
def test_series_only_a_few_tau_long_are_not_converged(lengths):
    phi = 0.9
    n = int(lengths * ar1_tau(phi))
    est = estimates(ar1(phi, n, 200, seed=lengths))
    converged = np.mean([e.converged for e in est])
    assert converged <= (0.0 if lengths == 3 else 0.05)
    assert all(e.reason for e in est if not e.converged)
    # and their errors are too small: lower bounds, as the reason says
    assert np.sqrt(np.mean([e.error**2 for e in est])) < ar1_mean_sd(phi, n)


def test_increments_of_a_bounded_position():
    """The flow of a cycle is the increment of the centre of mass: v_t = xi_(t+1) - xi_t + eta_t,
    a bounded jiggle xi (AR(1), phi = 0.5) and a small diffusive part eta (sd 0.3). The mean is
    (xi_n - xi_0) / n + mean(eta): its error is ~ 4 times below the naive one, and the lag-1
    autocorrelation of the series is strongly negative."""
    m, n = 300, 1000
    xi = ar1(0.5, n + 1, m, seed=21)
    eta = 0.3 * np.random.default_rng(22).standard_normal((m, n))
    v = np.diff(xi, axis=1) + eta
    var_xi = 1.0 / (1.0 - 0.25)
    truth = math.sqrt(2.0 * var_xi * (1.0 - 0.5**n) / n**2 + 0.09 / n)
    realised = v.mean(axis=1).std(ddof=1)
    assert abs(realised / truth - 1.0) < 3.0 / math.sqrt(2 * (m - 1))
    est = estimates(v)
    rms = math.sqrt(np.mean([e.error**2 for e in est]))
    naive = math.sqrt(np.mean(v.var(axis=1, ddof=1) / n))
    assert naive > 3.5 * truth
    # blocks of increments approach the plateau from above (the jiggle's share falls as 1 / B):
    # the estimate stays a little high at the blocks 1000 samples afford, never low
    assert 0.95 < rms / truth < 1.5
    assert np.mean([e.converged for e in est]) >= 0.9


def test_white_noise():
    x = np.random.default_rng(5).normal(2.0, 3.0, size=(200, 1000))
    est = estimates(x)
    assert abs(np.mean([e.tau for e in est]) - 1.0) < 0.1
    assert abs(np.mean([e.error for e in est]) / (3.0 / math.sqrt(1000)) - 1.0) < 0.05
    assert np.mean([e.converged for e in est]) >= 0.95
    assert all(e.n_eff == pytest.approx(1000 / e.tau) for e in est)


def test_constant_series_has_no_error():
    e = u.mean_error(np.full(50, 0.25))
    assert (e.mean, e.error, e.converged) == (0.25, 0.0, True)


@pytest.mark.parametrize("at", [400, 401])
def test_a_level_visited_in_two_cycles_has_no_zero_error(at):
    # one grain in a high level for two cycles of 900: z = s - v c is +a, -a there and 0
    # elsewhere, so block means that hold both cycles are all 0. An error of 0 would call the
    # level's flow exact; it is the least known of all.
    sums, counts = np.zeros(900), np.zeros(900)
    sums[at : at + 2] = [-729.2, -1285.7]
    counts[at : at + 2] = 400.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        e = u.ratio_error(sums, counts)
    assert e.mean == pytest.approx((-729.2 - 1285.7) / 800.0)
    assert e.error > 0.0 and math.isfinite(e.n_eff)
    assert not e.converged and e.reason
    assert e.error_error > 0.0


def test_reblocking_levels_and_plateau():
    x = ar1(0.9, 4096, 1, seed=9)[0]
    rb = u.reblocking(x)
    assert list(rb.lengths) == [2**k for k in range(12)]
    assert list(rb.blocks) == [4096 // 2**k for k in range(12)]
    assert rb.errors[0] == pytest.approx(x.std(ddof=1) / 64)
    # the blocked error grows to sqrt(tau) times the naive one; the plateau lies past tau = 19
    plateau = u.plateau_block(rb, x.size)
    assert plateau is not None and 19 < plateau <= 4096 // u.MIN_BLOCKS
    level = list(rb.lengths).index(plateau)
    assert abs(rb.errors[level] / rb.errors[0] / math.sqrt(19.0) - 1.0) < 0.35
    # a random walk never reaches one
    walk = np.cumsum(np.random.default_rng(1).standard_normal(4096))
    assert u.plateau_block(u.reblocking(walk), 4096) is None


def test_bad_series_are_refused():
    with pytest.raises(ValueError, match="one-dimensional"):
        u.mean_error(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="non-finite"):
        u.mean_error([1.0, math.nan, 2.0])
    with pytest.raises(ValueError, match="at least 2"):
        u.mean_error([1.0])


def step_series(step_at, n=1000, height=3.0, seed=0):
    """AR(1) noise (phi = 0.5, sd 1.15) that starts `height` higher and drops at step_at."""
    x = ar1(0.5, n, 1, seed)[0]
    x[:step_at] += height
    return x


@pytest.mark.parametrize("step_at", [250, 400])
def test_equilibration_finds_a_step(step_at):
    x = step_series(step_at, seed=step_at)
    eq = u.equilibration(x)
    assert step_at <= eq.start <= step_at + 60 and eq.settled and not eq.reason
    e = u.settled_mean(x)
    assert e.start == eq.start and e.n == x.size - eq.start
    assert abs(e.mean) < 4 * e.error and e.converged  # the settled part has mean 0


def test_equilibration_floor_and_early_step():
    eq = u.equilibration(step_series(30), floor=100)
    assert eq.detected < 100 and eq.start == 100 and eq.settled
    with pytest.raises(ValueError, match="floor"):
        u.equilibration(np.zeros(50), floor=100)


def test_a_drift_to_the_end_is_not_settled():
    rng = np.random.default_rng(3)
    x = np.linspace(0.0, 5.0, 1000) + rng.standard_normal(1000)
    eq = u.equilibration(x)
    assert not eq.settled and "not settled" in eq.reason
    e = u.settled_mean(x)
    assert not e.converged and "not settled" in e.reason
    # a late step: MSER cannot place it (it ends in the last half), the reblocking sees memory
    late = u.settled_mean(step_series(800, seed=8))
    assert not late.converged and "plateau" in late.reason


def level_series(m, n, v, seed):
    """m realisations of a level's per-cycle sums and counts: a count that fluctuates about 40
    with memory, grains moving at v plus a correlated common velocity and independent noise."""
    rng = np.random.default_rng(seed)
    counts = np.rint(40.0 + 6.0 * ar1(0.7, n, m, seed + 1)).clip(1)
    common = 0.05 * ar1(0.85, n, m, seed + 2)
    sums = counts * (v + common) + rng.standard_normal((m, n)) * np.sqrt(counts) * 0.2
    return sums, counts


def test_ratio_error_against_monte_carlo():
    m, n, v = 300, 2000, -0.02
    sums, counts = level_series(m, n, v, seed=11)
    est = [u.ratio_error(s, c) for s, c in zip(sums, counts)]
    values = np.array([e.mean for e in est])
    assert values == pytest.approx(sums.sum(axis=1) / counts.sum(axis=1), rel=1e-12)
    # the truth of the scatter: the realised spread of the ratio over independent realisations
    realised = values.std(ddof=1)
    sampling = 1.0 / math.sqrt(2 * (m - 1))
    rms = math.sqrt(np.mean([e.error**2 for e in est]))
    assert abs(rms / realised - 1.0) < 3 * sampling + 0.05
    assert abs(values.mean() - v) < 4 * realised / math.sqrt(m)
    assert np.mean([e.converged for e in est]) >= 0.95
    # a per-cycle mean of ratios would weigh the cycles wrongly; the plain error of the mean of
    # z ignores the memory: both are not the estimator
    naive = np.mean(
        [
            np.std(s - e.mean * c, ddof=1) / math.sqrt(n) / c.mean()
            for s, c, e in zip(sums, counts, est)
        ]
    )
    assert naive < 0.7 * realised


def test_ratio_bad_input():
    with pytest.raises(ValueError, match="differ in length"):
        u.ratio_error([1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match="no count"):
        u.ratio_error([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])


def fake(mean, error, converged=True, settled=True):
    return u.Estimate(
        mean,
        error,
        1.0,
        1000,
        1000.0,
        0.1 * error,
        converged,
        "" if converged else "short",
        error,
        8,
        100,
        settled,
    )


def replica_sets(r, m, scale, seed, converged=True):
    """m sets of r replicas of true value 1.0 whose real scatter is `scale` times the error each
    reports (errors between 0.01 and 0.03)."""
    rng = np.random.default_rng(seed)
    sig = rng.uniform(0.01, 0.03, size=(m, r))
    x = 1.0 + scale * sig * rng.standard_normal((m, r))
    return [
        u.combine_replicas([fake(a, b, converged) for a, b in zip(xs, ss)])
        for xs, ss in zip(x, sig)
    ]


def coverage(sets):
    return np.mean([abs(c.value - 1.0) < c.error for c in sets])


def test_consistent_replicas():
    sets = replica_sets(8, 2000, 1.0, seed=1)
    assert all(c.weighted and c.converged and c.dof == 7 for c in sets)
    # consistent sets are flagged inconsistent at the rate alpha
    assert abs(np.mean([not c.consistent for c in sets]) - u.ALPHA) < 0.01
    # the Birge inflation (only when chi2/dof > 1) makes the error a little conservative
    assert 0.68 <= coverage(sets) <= 0.80
    assert all(c.reason == "" for c in sets if c.consistent)


def test_inconsistent_replicas_are_reported_and_inflated():
    sets = replica_sets(8, 2000, 3.0, seed=2)  # the runs scatter 3x their errors
    flagged = np.mean([not c.consistent for c in sets])
    assert flagged > 0.9
    assert all("disagree" in c.reason for c in sets if not c.consistent)
    # the inflated error covers the truth as a one-sigma error should (Student t on 7 dof)
    assert abs(coverage(sets) - 0.683) < 0.03
    # without inflation the within-run error would cover far less
    plain = np.mean([abs(c.value - 1.0) < c.error / max(c.birge, 1.0) for c in sets])
    assert plain < 0.4


@pytest.mark.parametrize("r, converged", [(8, True), (3, False)])
def test_unconverged_replicas_take_their_error_from_the_scatter(r, converged):
    # their reported errors are lower bounds, a third of the real scatter
    sets = replica_sets(r, 2000, 3.0, seed=r, converged=False)
    assert all(not c.weighted and c.converged == converged for c in sets)
    assert all("not converged" in c.reason for c in sets)
    assert abs(coverage(sets) - 0.683) < 0.03


def test_a_memory_longer_than_the_runs_shows_in_the_replicas():
    """White noise plus a slow, faint component (AR(1), tau = 2000) that each 1000-sample run sees
    only as a constant offset: one run cannot know it, its replicas scatter by it."""
    m, r, n = 40, 8, 1000
    rng = np.random.default_rng(31)
    slow = 0.2 * ar1(0.999, n, m * r, seed=32) * math.sqrt(1 - 0.999**2)
    x = (rng.standard_normal((m * r, n)) + slow).reshape(m, r, n)
    sets = [u.combine_replicas(estimates(reps)) for reps in x]
    assert np.mean([not c.consistent for c in sets]) > 0.8
    assert all("disagree" in c.reason for c in sets if not c.consistent)
    # the point's error follows the scatter: the true value (0) within it about 68 % of sets
    assert 0.5 < np.mean([abs(c.value) < c.error for c in sets]) < 0.9


def test_unsettled_replicas_are_not_converged():
    est = [fake(1.0 + 0.01 * k, 0.01, converged=False, settled=k > 0) for k in range(6)]
    c = u.combine_replicas(est)
    assert not c.converged and "settled" in c.reason


def test_one_replica_is_its_estimate():
    c = u.combine_replicas([fake(0.5, 0.01)])
    assert (c.value, c.error, c.replicas, c.converged) == (0.5, 0.01, 1, True)
    with pytest.raises(ValueError, match="no replicas"):
        u.combine_replicas([])


def test_cycles_for_error_reaches_the_target():
    phi, n = 0.8, 2000
    e = u.settled_mean(ar1(phi, n, 1, seed=4)[0])
    need = u.cycles_for_error(e, e.error / 2)
    assert need == pytest.approx(e.start + 4 * e.n)
    # a run of that length has (on average over realisations) the target error
    longer = ar1(phi, int(need) - e.start, 100, seed=5)
    reached = np.sqrt(np.mean([u.mean_error(row).error ** 2 for row in longer]))
    assert abs(reached / (ar1_mean_sd(phi, int(need) - e.start)) - 1.0) < 0.1
    assert abs(reached / (e.error / 2) - 1.0) < 0.5  # e.error itself is uncertain by ~20 %


@pytest.mark.parametrize("target", [0, -0.01, math.nan, math.inf, "0.1"])
def test_bad_targets_are_refused(target):
    e = fake(0.1, 0.01)
    with pytest.raises(ValueError, match="target error"):
        u.plan(e, target, cap=10000)
    with pytest.raises(ValueError, match="target error"):
        u.cycles_for_error(e, target)


def test_plan_rules():
    good = fake(0.1, 0.01)  # converged: 1000 cycles after a start of 100
    assert u.plan(good, 0.02, cap=10000).action == "done"
    p = u.plan(good, 0.005, cap=10000)
    assert (p.action, p.cycles) == ("continue", 100 + 4 * 1000)
    # beyond the cap: replicas of the capped length
    p = u.plan(good, 0.001, cap=10000)
    assert p.action == "replicas" and p.cycles == 10000 and p.replicas >= u.MIN_SCATTER_REPLICAS
    assert u.plan(good, 0.0001, cap=10000, max_replicas=16).action == "cap"
    # not converged with tau = 1: continue to TOL tau, at least twice the length
    short = fake(0.1, 0.01, converged=False)
    p = u.plan(short, 0.005, cap=10000)
    assert p.action == "continue" and p.cycles == 2 * 1100
    # not converged within the cap (tau comparable to the cap): replicas
    p = u.plan(short, 0.005, cap=1500)
    assert p.action == "replicas" and p.replicas >= u.MIN_SCATTER_REPLICAS
    assert "not converged" in p.reason
    with pytest.raises(ValueError, match="cap"):
        u.plan(good, 0.005, cap=1)


def test_plan_replicas():
    agree = replica_sets(8, 1, 1.0, seed=7)[0]
    assert agree.consistent and agree.weighted
    assert u.plan_replicas(agree, 1.0, cycles=1000, cap=10000).action == "done"
    # replicas that agree continue, to four times the length for half the error
    p = u.plan_replicas(agree, agree.error / 2, cycles=1000, cap=10000)
    assert (p.action, p.cycles, p.replicas) == ("continue", 4000, 8)
    # beyond the cap: four times the replicas instead
    p = u.plan_replicas(agree, agree.error / 2, cycles=1000, cap=2000, max_replicas=64)
    assert (p.action, p.replicas) == ("replicas", 32)
    assert u.plan_replicas(agree, agree.error / 2, 1000, 2000, max_replicas=16).action == "cap"
    # replicas that disagree: more replicas, never a longer run
    disagree = next(c for c in replica_sets(8, 50, 3.0, seed=8) if not c.consistent)
    p = u.plan_replicas(disagree, disagree.error / 2, cycles=1000, cap=100000, max_replicas=64)
    assert p.action == "replicas" and p.replicas == 32 and "disagree" in p.reason
