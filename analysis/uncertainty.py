# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Honest errors of means of correlated per-cycle series, of ratios of per-cycle sums, of replica
sets, and the run length a target error needs: small pure functions on numpy arrays.

Which method and library does what, and why (docs/errors.md derives and measures every rule):

* The error of a mean is Flyvbjerg-Petersen reblocking (J. Chem. Phys. 91, 461 (1989)) read at
  its plateau, chosen by the criterion of Lee, Drummond and Needs (Phys. Rev. B 83, 245124
  (2011)) together with block means that no longer correlate with their neighbours. Written
  here: none of Debian's packages (pymbar, emcee, statsmodels, scipy) has it, and pyblock, which
  does, is not in Debian. Reblocking is the estimator because the flow of one cycle is the
  increment of the centre of mass over that cycle: its autocorrelation has a large negative
  lobe (-0.7 at lag 1 at take-off) and sums to nearly nothing, where an autocorrelation window
  stops at the first lag and returns a negative time (emcee) or clips the inefficiency to 1
  (pymbar's statisticalInefficiency: 3.5-3.9 times the true error there). Block means of the
  increments are what the flow over a block is, and their variance is measured directly.
* emcee.autocorr.integrated_time (Sokal's automatic window, c = 5), with the bias of the
  subtracted mean corrected (Wolff, Comput. Phys. Commun. 156, 143 (2004), eq. 49), gives the
  positive memory a window sees; emcee's own test, a series at least 50 of those times long,
  is the second half of the convergence rule. emcee is small, well kept and in Debian.
* The discarded start: the marginal standard error rule (MSER, White 1997; the standard of
  simulation output analysis) on block means at the reblocking plateau, with a floor (the
  paper's 100 cycles). pymbar.timeseries.detectEquilibration (Chodera 2016) maximises the
  uncorrelated samples left, judged by pymbar's statisticalInefficiency; on these series that
  is clipped to 1 everywhere, so it sees no transient (measured: a step of ten errors over the
  first 300 cycles of a take-off run found at cycle 0-11), and pymbar is not used.
* scipy.stats: chi-square and Student t quantiles for the replica combination.
statsmodels' acf would duplicate emcee's autocorrelation and is not used.

A mean whose estimate is not converged carries an error that is a lower bound (the run is too
short to see its own memory), with a reason; such an error is never to be drawn as an error bar.
"""

import functools
import math
from dataclasses import dataclass

import emcee.autocorr
import numpy as np
from scipy import stats

WINDOW_C = 5.0  # Sokal's window constant, emcee's default
TOL = 50.0  # a converged series is at least TOL tau_int long (emcee's default tol)
MIN_BLOCKS = 8  # the reblocking plateau must leave this many blocks
FLOOR = 100  # cycles always discarded: the paper's protocol
MIN_BATCHES = 20  # MSER needs this many block means to weigh a transient against the rest
ALPHA = 0.01  # replicas are inconsistent when their chi-square has a p-value below this
MIN_SCATTER_REPLICAS = 4  # fewest replicas whose scatter alone is an error estimate
ONE_SIGMA = stats.norm.cdf(1.0)  # 0.8413: the quantile of a one-sigma half-width

emcee.autocorr.logger.disabled = True  # its warning is our converged flag and reason


@dataclass(frozen=True)
class Estimate:
    """The mean of a (per-cycle) series and its error. tau is the statistical inefficiency in
    samples, var(mean) = tau var / n (below 1 for an anticorrelated series), n_eff = n / tau;
    error_error is the standard error of error. tau_window is emcee's windowed integrated
    autocorrelation time (nan where the window sums to no positive time). converged is False,
    with a reason, when error is only a lower bound. plateau_block is the block length of the
    reblocking plateau (None: none reached). start is the number of samples discarded before
    the n (0 unless equilibration chose it), settled False when the series had not settled by
    its end."""

    mean: float
    error: float
    tau: float
    n: int
    n_eff: float
    error_error: float
    converged: bool
    reason: str
    tau_window: float
    plateau_block: int = None
    start: int = 0
    settled: bool = True


@dataclass(frozen=True)
class Reblocking:
    """Flyvbjerg-Petersen reblocking: for each block length (1, 2, 4, ... samples) the number
    of blocks, the naive error of the mean of their means, its standard error, and the lag-1
    autocorrelation of the block means (nan with fewer than 3 blocks)."""

    lengths: np.ndarray
    blocks: np.ndarray
    errors: np.ndarray
    error_errors: np.ndarray
    lag1: np.ndarray


def _series(x, name="x") -> np.ndarray:
    x = np.asarray(x, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"{name}: a one-dimensional series is needed, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name}: the series holds non-finite values")
    return x


def _lag1(y) -> float:
    if y.size < 3:
        return math.nan
    d = y - y.mean()
    den = float(np.dot(d, d))
    return float(np.dot(d[:-1], d[1:]) / den) if den > 0.0 else 0.0


def reblocking(x) -> Reblocking:
    """Block the series into pairs, pairs of pairs, ... (a trailing odd sample dropped at each
    level) while two or more blocks remain, and give the error of the mean at each level."""
    y = _series(x)
    lengths, blocks, errors, lag1 = [], [], [], []
    length = 1
    while y.size >= 2:
        lengths.append(length)
        blocks.append(y.size)
        errors.append(math.sqrt(y.var(ddof=1) / y.size))
        lag1.append(_lag1(y))
        pairs = y.size // 2
        y = 0.5 * (y[0 : 2 * pairs : 2] + y[1 : 2 * pairs : 2])
        length *= 2
    blocks = np.array(blocks)
    errors = np.array(errors)
    return Reblocking(
        np.array(lengths),
        blocks,
        errors,
        errors / np.sqrt(2.0 * (blocks - 1)),
        np.array(lag1),
    )


def plateau_block(rb: Reblocking, n: int, min_blocks=MIN_BLOCKS):
    """The shortest block length B at which the reblocked error has reached its plateau, among
    levels with at least min_blocks blocks: the criterion of Lee, Drummond and Needs,
    B^3 > 2 n g_B^2 with g_B = (error_B / error_1)^2 the inefficiency the blocks see, and block
    means uncorrelated with their neighbours (|lag-1 autocorrelation| < 2 / sqrt(blocks)), which
    a series of increments (a falling curve) needs as well, and block means that differ (equal
    ones give g_B = 0, which passes the criterion but measures nothing). None if no level
    qualifies."""
    if rb.errors.size == 0 or rb.errors[0] == 0.0:
        return None
    g = (rb.errors / rb.errors[0]) ** 2
    ok = (
        (rb.lengths.astype(float) ** 3 > 2.0 * n * g**2)
        & (rb.blocks >= min_blocks)
        & (np.abs(rb.lag1) < 2.0 / np.sqrt(rb.blocks))
        & (rb.errors > 0.0)
    )
    return int(rb.lengths[np.argmax(ok)]) if ok.any() else None


def integrated_time(x, c=WINDOW_C) -> float:
    """tau_int of the series (emcee's windowed estimate) corrected for the bias of the subtracted
    mean, tau (1 + (2W + 1)/n) with the window W = c tau; nan when the window sums to no
    positive time (an anticorrelated series: the flow per cycle is the increment of a position)."""
    x = _series(x)
    tau = float(emcee.autocorr.integrated_time(x, c=c, tol=0)[0])
    if not tau > 0.0:
        return math.nan
    return tau * (1.0 + (2.0 * c * tau + 1.0) / x.size)


def mean_error(x, tol=TOL, min_blocks=MIN_BLOCKS, c=WINDOW_C) -> Estimate:
    """The mean of a correlated series and its error: the reblocked error at the plateau.
    Converged when the plateau is reached (plateau_block) and the series is at least tol
    tau_window long (emcee's test; void when the window sees no positive memory); otherwise the
    error, at the longest blocks that leave min_blocks, is a lower bound and reason says why."""
    x = _series(x)
    n = x.size
    if n < 2:
        raise ValueError(f"x: at least 2 samples are needed, got {n}")
    mean = float(x.mean())
    if float(x.var()) == 0.0:
        return Estimate(mean, 0.0, 1.0, n, float(n), 0.0, True, "", 1.0, 1)
    rb = reblocking(x)
    plateau = plateau_block(rb, n, min_blocks)
    reasons = []
    if plateau is None:
        enough = np.nonzero(rb.blocks >= min(min_blocks, rb.blocks[0]))[0]
        level = int(enough[-1])
        reasons.append(
            f"no reblocking plateau with {min_blocks} or more blocks (at blocks of "
            f"{rb.lengths[level]} the error is {rb.errors[level] / rb.errors[0]:.2f}x the naive "
            f"one, block means correlated {rb.lag1[level]:+.2f})"
        )
    else:
        level = list(rb.lengths).index(plateau)
    error = float(rb.errors[level])
    if error == 0.0:
        # samples that differ but block means that do not: a few nonzero samples cancelling
        # within a block (a level a grain visited in a few cycles). The blocks measure nothing;
        # the naive error stands in, marked.
        reasons.append(
            f"the block means at blocks of {rb.lengths[level]} are all equal though the samples "
            "differ (too few nonzero samples): the naive error is given"
        )
        level = 0
        error = float(rb.errors[0])
    tau = (error / rb.errors[0]) ** 2
    tau_window = integrated_time(x, c)
    if n < tol * tau_window:
        reasons.append(
            f"{n} samples are {n / tau_window:.0f} windowed tau_int ({tau_window:.3g}), "
            f"need {tol:g}"
        )
    return Estimate(
        mean,
        error,
        tau,
        n,
        n / tau,
        float(rb.error_errors[level]),
        not reasons,
        "; ".join(reasons),
        tau_window,
        plateau,
    )


def ratio_error(sums, counts, **kw) -> Estimate:
    """The ratio v = sum(sums) / sum(counts) of two per-cycle series (a level's flow: the sum of
    vx over its grains and the number of them, per cycle) and its error by the delta method:
    the error of the mean of z_t = s_t - v c_t, itself correlated, over mean(c). Convergence as
    mean_error's, on z."""
    s = _series(sums, "sums")
    c = _series(counts, "counts")
    if s.shape != c.shape:
        raise ValueError(f"sums and counts differ in length ({s.size} and {c.size})")
    total = c.sum()
    if not total > 0.0:
        raise ValueError("counts: the series sums to no count, the ratio is undefined")
    v = float(s.sum() / total)
    z = mean_error(s - v * c, **kw)
    scale = float(c.mean())
    return Estimate(
        v,
        z.error / scale,
        z.tau,
        z.n,
        z.n_eff,
        z.error_error / scale,
        z.converged,
        z.reason,
        z.tau_window,
        z.plateau_block,
    )


@dataclass(frozen=True)
class Equilibration:
    """Where the settled part of a series starts: start = max(floor, detected), detected by
    MSER on block means of `batch` samples; settled False (with reason) when MSER's statistic
    still falls at half the series (its bound): the series drifts on to its end."""

    start: int
    detected: int
    floor: int
    batch: int
    settled: bool
    reason: str


def mser_start(y) -> int:
    """The truncation d of the marginal standard error rule (MSER: White, Simulation 69, 323
    (1997)): the d that minimises sum_(j >= d) (y_j - mean(y[d:]))^2 / (m - d)^2, the squared
    standard error of what remains, over the first half (d <= m / 2: beyond, the few means left
    cannot judge themselves, the rule's usual bound)."""
    y = np.asarray(y, dtype=float)
    m = y.size
    tail = np.cumsum(y[::-1])[::-1]
    tail2 = np.cumsum((y * y)[::-1])[::-1]
    left = np.arange(m, 0, -1, dtype=float)
    stat = (tail2 - tail * tail / left) / left**2
    return int(np.argmin(stat[: m // 2 + 1]))


def equilibration(x, floor=FLOOR, min_batches=MIN_BATCHES) -> Equilibration:
    """The start of the settled part of a series, never before floor: MSER on block means whose
    length is the reblocking plateau of the series (block means uncorrelated, as MSER assumes;
    the per-cycle flow is anticorrelated), or the longest blocks that leave min_batches."""
    x = _series(x)
    n = x.size
    if floor < 0 or floor > n - 2:
        raise ValueError(f"floor: {floor} cycles cannot be discarded from a series of {n}")
    rb = reblocking(x)
    affordable = rb.lengths[rb.blocks >= min_batches]
    if affordable.size == 0:
        return Equilibration(floor, 0, floor, 1, False, f"not settled: {n} samples are too few")
    batch = min(plateau_block(rb, n) or affordable[-1], affordable[-1])
    m = n // batch
    d = mser_start(x[: m * batch].reshape(m, batch).mean(axis=1))
    detected = int(batch * d)
    start = max(floor, detected)
    if d >= m // 2:
        return Equilibration(
            start,
            detected,
            floor,
            int(batch),
            False,
            f"not settled: the series drifts until sample {detected} of {n}",
        )
    return Equilibration(start, detected, floor, int(batch), True, "")


def settled_mean(x, floor=FLOOR, **kw) -> Estimate:
    """The mean of a run's per-cycle series after the discard equilibration chooses, with its
    error; a series that has not settled is not converged."""
    eq = equilibration(x, floor)
    est = mean_error(np.asarray(x, dtype=float)[eq.start :], **kw)
    reason = "; ".join(r for r in (eq.reason, est.reason) if r)
    return Estimate(
        **{
            **est.__dict__,
            "start": eq.start,
            "settled": eq.settled,
            "converged": est.converged and eq.settled,
            "reason": reason,
        }
    )


@dataclass(frozen=True)
class Combined:
    """The value of a point from R replicas and its one-sigma error (the half-width of a 68 %
    interval). weighted: the inverse-variance mean of converged replicas (else the plain mean);
    chi2 on dof = R - 1 with its p-value and the Birge ratio sqrt(chi2 / dof) of the replicas
    about it; consistent False when p < ALPHA (reason says so: the within-run errors miss a
    memory the replicas show). converged False, with reason, when error is a lower bound."""

    value: float
    error: float
    replicas: int
    weighted: bool
    chi2: float
    dof: int
    p_value: float
    birge: float
    consistent: bool
    converged: bool
    reason: str


@functools.lru_cache(maxsize=None)
def student_factor(dof: int) -> float:
    """How much wider a one-sigma (68.3 %) interval is when the sigma is estimated on dof
    degrees of freedom: the Student t quantile over the normal one (1.08 for 7)."""
    return float(stats.t.ppf(ONE_SIGMA, dof))


def pooled_errors(estimates) -> np.ndarray:
    """The errors of replicas of one point (runs of the same physics with different seeds, so
    the same per-sample variance and memory: error_i^2 n_i estimates one quantity s^2) pooled:
    s / sqrt(n_i), s^2 the n-weighted mean of error_i^2 n_i. Each replica's own error is noisy
    (a reblocking plateau of few blocks), and on a correlated series it is smallest where the
    run has wandered furthest from the truth: weights from it would favour those runs."""
    n = np.array([e.n for e in estimates], dtype=float)
    s2 = np.sum(n * np.array([e.error for e in estimates]) ** 2 * n) / np.sum(n)
    return np.sqrt(s2 / n)


def combine_replicas(
    estimates, alpha=ALPHA, min_scatter=MIN_SCATTER_REPLICAS, pool=False
) -> Combined:
    """One point from independent replicas (Estimates of runs with different seeds). pool: the
    replicas are of one point, their errors pooled (pooled_errors) before they are combined.

    All converged: the inverse-variance mean, its error 1/sqrt(sum w) multiplied by the Birge
    ratio (the common factor k of x_i ~ N(mu, k^2 sigma_i^2), estimated by chi2/dof) times the
    Student t quantile on R - 1 degrees of freedom over the normal one (k is itself estimated
    from R replicas), where that product exceeds 1: never below the within-run error, and
    continuous in the scatter (a rule that stops on the error must not see it jump). Some not converged (their errors are lower bounds, no weights): the plain mean,
    its error the larger of the scatter's, t s / sqrt(R), and the within-run bound,
    sqrt(sum sigma_i^2) / R; converged only with min_scatter replicas or more, all settled."""
    est = list(estimates)
    r = len(est)
    if r == 0:
        raise ValueError("estimates: no replicas to combine")
    x = np.array([e.mean for e in est])
    sig = pooled_errors(est) if pool and r > 1 else np.array([e.error for e in est])
    if r == 1:
        e = est[0]
        return Combined(
            e.mean, e.error, 1, False, 0.0, 0, 1.0, math.nan, True, e.converged, e.reason
        )
    dof = r - 1
    t = student_factor(dof)
    all_converged = all(e.converged for e in est)
    reasons = []
    if all_converged and np.all(sig > 0.0):
        w = 1.0 / sig**2
        value = float(np.sum(w * x) / np.sum(w))
        chi2 = float(np.sum(w * (x - value) ** 2))
        birge = math.sqrt(chi2 / dof)
        error = max(1.0, birge * t) / math.sqrt(np.sum(w))
        weighted = True
        converged = True
    else:
        value = float(x.mean())
        scatter = t * float(x.std(ddof=1)) / math.sqrt(r)
        error = max(scatter, math.sqrt(float(np.sum(sig**2))) / r)
        with np.errstate(divide="ignore", invalid="ignore"):
            chi2 = float(np.sum(((x - value) / sig) ** 2)) if np.all(sig > 0.0) else math.inf
        birge = math.sqrt(chi2 / dof)
        weighted = False
        unconverged = sum(not e.converged for e in est)
        converged = r >= min_scatter and all(e.settled for e in est)
        if unconverged:
            reasons.append(f"{unconverged} of {r} replicas not converged: error from their scatter")
        if r < min_scatter:
            reasons.append(f"{r} replicas, {min_scatter} needed for an error from their scatter")
        if not all(e.settled for e in est):
            reasons.append("a replica has not settled: the scatter cannot show the common drift")
    p = float(stats.chi2.sf(chi2, dof))
    consistent = p >= alpha
    if not consistent:
        reasons.insert(
            0,
            f"replicas disagree: chi2/dof = {chi2 / dof:.2f} on {dof} dof (p = {p:.2g}), "
            f"error inflated by the Birge ratio {birge:.2f}",
        )
    return Combined(
        value, error, r, weighted, chi2, dof, p, birge, consistent, converged, "; ".join(reasons)
    )


def cycles_for_error(estimate: Estimate, target: float) -> float:
    """The length of run (in samples, the discarded start included) whose error would be target,
    from error ~ n^-1/2 at fixed tau and variance: start + n (error / target)^2. For an estimate
    that is not converged this is a lower bound, as its error is."""
    check_target(target)
    return estimate.start + estimate.n * (estimate.error / target) ** 2


@dataclass(frozen=True)
class Plan:
    """What a point needs next to reach a target error: action 'done', 'continue' (the run to
    `cycles` in all), 'replicas' (`replicas` runs in all, each of `cycles`) or 'cap' (the target
    is out of reach within the caps); reason says why."""

    action: str
    cycles: int
    replicas: int
    reason: str


def check_target(target):
    """ValueError unless a target error is a positive finite number."""
    if not (isinstance(target, (int, float)) and math.isfinite(target) and target > 0):
        raise ValueError(f"target error: a positive finite number is needed, got {target!r}")


def plan(estimate: Estimate, target: float, cap: int, replicas=1, max_replicas=16) -> Plan:
    """The next step of a run whose estimate (of one run, settled_mean) misses a target error.

    Continue the run while it is converged and the length it needs is within the cap per run:
    continuing costs only the new cycles, a replica pays its own transient and is no better
    estimate. A run that is not converged has a memory comparable to its length: continue to
    the length convergence needs (TOL tau_window, and at least twice the present length, as
    the memory may be longer than it shows) while that is within the cap and the run has
    settled; beyond it, only the scatter of replicas can tell the error: run replicas of the
    capped length, MIN_SCATTER_REPLICAS at first, then as many as the scatter's error needs.
    'cap' when even max_replicas cannot reach the target."""
    check_target(target)
    if cap < 2:
        raise ValueError(f"cap: at least 2 cycles per run are needed, got {cap}")
    total = estimate.start + estimate.n
    if estimate.converged and estimate.error <= target:
        return Plan("done", total, replicas, f"error {estimate.error:.3g} <= target {target:.3g}")
    if estimate.converged:
        need = math.ceil(cycles_for_error(estimate, target))
        if need <= cap:
            return Plan("continue", need, replicas, f"converged; {need} cycles reach {target:.3g}")
        runs = math.ceil(replicas * (need - estimate.start) / max(cap - estimate.start, 1))
        return _replicas(max(runs, MIN_SCATTER_REPLICAS), cap, max_replicas, f"{need} > cap {cap}")
    window = estimate.tau_window if math.isfinite(estimate.tau_window) else 0.0
    need = math.ceil(max(estimate.start + TOL * window, 2 * total))
    if need <= cap and estimate.settled:
        return Plan("continue", need, replicas, f"not converged ({estimate.reason}); run to {need}")
    runs = math.ceil(replicas * (estimate.error / target) ** 2)
    why = f"not converged within cap {cap} ({estimate.reason})"
    return _replicas(max(runs, MIN_SCATTER_REPLICAS, replicas), cap, max_replicas, why)


def _replicas(runs, cap, max_replicas, why) -> Plan:
    if runs > max_replicas:
        return Plan("cap", cap, max_replicas, f"{why}; {runs} replicas needed > {max_replicas}")
    return Plan("replicas", cap, runs, f"{why}; {runs} replicas of {cap} cycles")


def plan_replicas(
    combined: Combined, target: float, cycles: int, cap: int, max_replicas=16
) -> Plan:
    """The next step of a point measured as replicas of `cycles` cycles each (the rule the
    docs recommend): done when the combined error is converged and at most target. While the
    replicas agree (each converged, chi-square consistent), continue every one of them, to
    cycles (error / target)^2 in all, if that is within the cap: the same cycles buy the same
    error, and no new transient is paid. Where they disagree, or a replica is not converged, the
    memory is longer than the runs and only more replicas shrink the error (as 1/sqrt(R)): add
    them, at the capped length, in proportion to (error / target)^2."""
    check_target(target)
    r = combined.replicas
    if combined.converged and combined.error <= target:
        return Plan("done", cycles, r, f"error {combined.error:.3g} <= {target:.3g}")
    grow = (combined.error / target) ** 2
    if combined.weighted and combined.consistent:
        need = math.ceil(cycles * grow)
        if need <= cap:
            return Plan(
                "continue", need, r, f"replicas agree; {need} cycles each reach {target:.3g}"
            )
    runs = max(math.ceil(r * grow), MIN_SCATTER_REPLICAS, r + 1)
    why = f"replica error {combined.error:.3g} > {target:.3g}" + (
        "" if combined.consistent else " (replicas disagree)"
    )
    return _replicas(runs, cap, max_replicas, why)
