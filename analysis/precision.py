# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The honest value of a point from its replicas' per-cycle series, and the rule that runs a point
until its error reaches a target: the replicas' seeds, when to stop them, when to add one. Pure
functions on arrays; the estimators are analysis/uncertainty.py's, and docs/errors.md derives the
rule and measures it against seed ensembles.

A point is R replicas, runs of the same parameters with different seeds. Each replica's series
gives its own estimate (the discarded start chosen from the data, the paper's discard as the
floor; the levels from the same start); the point's value and error are the replicas' combination
(uncertainty.combine_replicas), overall and per level. One run alone has an error no replica has
checked: where the layer's memory is as long as the run it is a lower bound (docs/errors.md), and
every table and figure says which kind an error is."""

import hashlib
import math
from dataclasses import dataclass, replace

import numpy as np

from analysis import uncertainty

CONTOUR_INTERVAL = 0.013  # sigma/tau: the contour interval of the paper's Figs. 2-4
STILL = 1e-9  # |flow| below this is no flow at all (round-off of zero)
# The error the cycles a point needs are given for when no target is set (results.csv's
# cycles_needed): half the contour interval, so that neighbouring contours are two errors apart.
REFERENCE_ERROR = CONTOUR_INTERVAL / 2
REPLICAS = uncertainty.MIN_SCATTER_REPLICAS  # replicas of a target-error point by default
MAX_REPLICAS = 16  # at most this many replicas per point
MAX_CYCLES = 5000  # cycles per replica at most (five times the paper's protocol)
# Guards against the optimism of stopping when an estimate first looks good (docs/errors.md,
# Runs that stop at a target): every replica runs this many cycles beyond the discard floor before
# the point may stop, and the rule looks again only once the point's cycles have grown by
# LOOK_GROWTH since its last look.
MIN_MEASURED = 200
LOOK_GROWTH = 1.2
# 'cap' before the replicas reach their cap only when the projection needs this many times the
# replicas allowed (a projection from the first cycles is rough)
HOPELESS = 4
BLOCK_CYCLES = 20  # the block length of a target-error run: the engine reads its control file then
# levels holding fewer grains on average are not held to a level target (their flow is noise)
LEVEL_MIN_GRAINS = 2.0
SEEDS = (1, 900000000)  # the deck's range of seed (inputs/parameters.lmp)


def replica_seed(seed: int, k: int) -> int:
    """The seed of replica k of a point whose seed is `seed`: replica 0 runs with the point's own
    seed (a point of one replica is the plain run), replica k > 0 with a number drawn from a hash
    of both (deterministic, spread over the deck's range, different from the point's seed and from
    every other replica's)."""
    lo, hi = SEEDS
    taken = {int(seed)}
    for j in range(1, k + 1):
        n = 0
        while True:
            digest = hashlib.sha256(f"sawtooth replica {int(seed)} {j} {n}".encode()).digest()
            s = lo + int.from_bytes(digest[:8], "little") % (hi - lo + 1)
            if s not in taken:
                break
            n += 1
        taken.add(s)
        if j == k:
            return s
    return int(seed)


# ---------------------------------------------------------------------------------------------
# One run


@dataclass(frozen=True)
class Series:
    """The per-cycle series of one run (ENGINE_CONTRACT.md section 1): the overall flow of each
    cycle, each level's sum of vx and grain-steps per cycle (columns: levels 0, 1, ...), the
    grain-steps of the whole layer per cycle, and the run's grains."""

    flow: np.ndarray
    level_sums: np.ndarray
    level_counts: np.ndarray
    count: np.ndarray
    grains: int

    @classmethod
    def from_table(cls, table, columns, grains) -> "Series":
        """The series of an engine's table (rows: cycles; columns named as the summary names
        them: sum_vx, count, then sum_vx_L, count_L per level and count_above)."""
        table = np.asarray(table, dtype=float).reshape(-1, len(columns))
        col = {name: table[:, k] for k, name in enumerate(columns)}
        for name in ("sum_vx", "count"):
            if name not in col:
                raise ValueError(f"series: no column {name} (columns: {', '.join(columns)})")
        count = col["count"]
        if np.any(count <= 0):
            raise ValueError("series: a cycle counts no grain-steps")
        levels = sorted(int(n[6:]) for n in columns if n.startswith("count_") and n[6:].isdigit())
        sums = [col[f"sum_vx_{l}"] for l in levels]
        counts = [col[f"count_{l}"] for l in levels]
        shape = (table.shape[0], len(levels))
        return cls(
            col["sum_vx"] / count,
            np.stack(sums, axis=1) if levels else np.zeros(shape),
            np.stack(counts, axis=1) if levels else np.zeros(shape),
            count,
            int(grains),
        )

    @property
    def cycles(self) -> int:
        return int(self.flow.size)

    def head(self, cycles: int) -> "Series":
        """The first `cycles` cycles: the series of the run stopped there (the engines guarantee
        that a run ended at cycle C is, up to C, the run of any length)."""
        return Series(
            self.flow[:cycles],
            self.level_sums[:cycles],
            self.level_counts[:cycles],
            self.count[:cycles],
            self.grains,
        )


@dataclass(frozen=True)
class RunEstimate:
    """One run's estimates: its cycles, the overall flow's (uncertainty.settled_mean: None when the
    run is too short for one, reason says why), each level's (the ratio estimator from the same
    discarded start, for the levels that held grains after it) and each level's mean grains."""

    cycles: int
    overall: uncertainty.Estimate
    levels: dict
    grains: dict
    reason: str = ""


def run_estimate(series: Series, floor: int) -> RunEstimate:
    """The estimates of one run's series, at least `floor` cycles discarded (the protocol's own
    discard: the paper's 100 cycles at its protocol), more where the data say the start had not
    settled (uncertainty.equilibration)."""
    n = series.cycles
    if n < floor + 2:
        return RunEstimate(n, None, {}, {}, f"{n} cycles: fewer than the {floor} discarded + 2")
    overall = uncertainty.settled_mean(series.flow, floor=floor)
    start = overall.start
    total = float(series.count[start:].sum())
    levels, grains = {}, {}
    for l in range(series.level_counts.shape[1]):
        c = series.level_counts[start:, l]
        if c.sum() <= 0:
            continue
        e = uncertainty.ratio_error(series.level_sums[start:, l], c)
        levels[l] = replace(
            e,
            start=start,
            settled=overall.settled,
            converged=e.converged and overall.settled,
            reason="; ".join(
                r for r in ((overall.reason if not overall.settled else ""), e.reason) if r
            ),
        )
        grains[l] = float(c.sum()) / total * series.grains
    return RunEstimate(n, overall, levels, grains)


# ---------------------------------------------------------------------------------------------
# A point: its replicas combined


@dataclass(frozen=True)
class PointEstimate:
    """A point's value from its replicas (runs: their RunEstimates, in replica order): the
    combination of the overall flows (None while no replica has an estimate) and of each level's
    flow over the replicas that have one."""

    runs: tuple
    overall: uncertainty.Combined
    levels: dict

    @property
    def estimated(self) -> list:
        """The runs that have an estimate."""
        return [r for r in self.runs if r.overall is not None]

    @property
    def replicas(self) -> int:
        return len(self.runs)

    @property
    def cycles(self) -> int:
        """Cycles run by all replicas together, their discarded starts included."""
        return sum(r.cycles for r in self.runs)

    @property
    def start(self):
        """The largest discarded start among the replicas (cycles), None without an estimate."""
        return max((r.overall.start for r in self.estimated), default=None)

    @property
    def tau(self):
        """The statistical inefficiency of the overall flow in cycles, var(mean) = tau var / n
        (the mean over the replicas; below 1 where the per-cycle flow is anticorrelated)."""
        taus = [r.overall.tau for r in self.estimated]
        return float(np.mean(taus)) if taus else None

    @property
    def error_from(self) -> str:
        """What the error is: 'replicas' (combined from several) or 'one run' (no replica has
        checked it: a lower bound where the layer's memory is as long as the run)."""
        return "replicas" if len(self.estimated) > 1 else "one run"

    def grains(self, level) -> float:
        """The mean grains of a level over the replicas that measured it."""
        g = [r.grains[level] for r in self.runs if level in r.grains]
        return float(np.mean(g)) if g else 0.0

    def cycles_needed(self, error: float):
        """The cycles (all replicas together, their discarded starts included) that would give
        the overall flow the error `error` with as many replicas: sum of the starts + the measured
        cycles x (error now / error)^2, error ~ 1/sqrt(cycles) (uncertainty.cycles_for_error for
        one run). A lower bound where the estimate is not converged; None without an estimate."""
        uncertainty.check_target(error)
        if self.overall is None:
            return None
        runs = self.estimated
        measured = sum(r.overall.n for r in runs)
        return sum(r.overall.start for r in runs) + measured * (self.overall.error / error) ** 2


def combine(runs) -> PointEstimate:
    """The point of the given replicas' RunEstimates."""
    runs = tuple(runs)
    overall = [r.overall for r in runs if r.overall is not None]
    levels = {}
    for l in sorted({l for r in runs for l in r.levels}):
        levels[l] = uncertainty.combine_replicas(
            [r.levels[l] for r in runs if l in r.levels], pool=True
        )
    combined = uncertainty.combine_replicas(overall, pool=True) if overall else None
    return PointEstimate(runs, combined, levels)


def flag(point: PointEstimate, stopped_by="") -> str:
    """What is doubtful about a point's error, for the tables' flag column and the figures' open
    marker ('' when nothing is): not converged (a lower bound), replicas that disagree (their
    scatter is beyond their errors: the error is inflated, the disagreement kept), a cap reached
    before the target, no estimate at all."""
    c = point.overall
    if c is None:
        return "no estimate"
    words = []
    if not c.converged:
        words.append("not converged")
    # replicas that all have no flow (round-off zeros below take-off) agree, whatever their
    # round-off errors' chi-square says
    still = all(abs(r.overall.mean) < STILL for r in point.estimated)
    if not c.consistent and not still:
        words.append("replicas disagree")
    if stopped_by == "cap":
        words.append("cap reached")
    return ", ".join(words)


# ---------------------------------------------------------------------------------------------
# Runs that stop at a target


@dataclass(frozen=True)
class Target:
    """What a target-error point asks: the overall flow's error at most `error` (sigma/tau), each
    level's (those with LEVEL_MIN_GRAINS or more) at most level_error if given; `replicas` to
    start with, at most max_replicas, each run at most max_cycles cycles and at least min_measured
    beyond the discard floor before the point may stop."""

    error: float
    level_error: float = None
    max_cycles: int = MAX_CYCLES
    replicas: int = REPLICAS
    max_replicas: int = MAX_REPLICAS
    min_measured: int = MIN_MEASURED

    def min_cycles(self, floor: int) -> int:
        """The cycles every replica runs before the point may stop."""
        return floor + self.min_measured


def check(target: Target, floor: int, option="--target-error"):
    """ValueError naming the option (as the command line spells it) unless the target can be
    run: errors positive and finite, replicas between 1 and max_replicas, a cap that leaves the
    minimum length after the floor."""
    for name, value in (
        (option, target.error),
        (option.replace("error", "level-error"), target.level_error),
    ):
        if value is None and name != option:
            continue
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
            or value <= 0
        ):
            raise ValueError(
                f"{name} {value!r}: the error to reach must be a positive finite number "
                "(sigma/tau), e.g. 0.0065"
            )
    if not 1 <= target.replicas <= target.max_replicas:
        raise ValueError(
            f"--replicas {target.replicas}: must be between 1 and --max-replicas "
            f"{target.max_replicas}"
        )
    if target.max_cycles < target.min_cycles(floor):
        raise ValueError(
            f"--max-cycles {target.max_cycles}: a replica runs at least the discarded "
            f"{floor} + {target.min_measured} cycles before it may stop; the cap must be at least "
            f"{target.min_cycles(floor)}"
        )


@dataclass(frozen=True)
class Decision:
    """What a target-error point does next: 'wait' (its replicas go on until each has run `look`
    cycles or ended, when the rule looks again), 'stop' (the target is met: end every replica),
    'add' (run `replicas` in all: start the missing ones) or 'cap' (the target cannot be reached
    within the caps: end every replica, the point reports its error as it is); reason says why."""

    action: str
    replicas: int
    reason: str
    look: int = 0


def _checks(point: PointEstimate, target: Target):
    """(Combined, target, what) for the overall flow and every level held to a level target."""
    checks = [(point.overall, target.error, "overall flow")]
    if target.level_error is not None:
        for l, c in point.levels.items():
            if point.grains(l) >= LEVEL_MIN_GRAINS:
                checks.append((c, target.level_error, f"level {l}"))
    return checks


def decide(point: PointEstimate, ended, target: Target, floor: int) -> Decision:
    """The next step of a point toward a target error, from its replicas' estimates now and
    which of them have ended (their cap reached, or stopped).

    Every replica must have run target.min_cycles(floor) first. Met when every checked flow's
    combined error is converged and at most its target. Otherwise, for the worst of them (the
    largest error over target): while the replicas agree (converged, chi-square consistent),
    they go on to the length the error needs, start + measured (error / target)^2, and the
    rule looks again only there (a look at every block would stop on the first error that
    happens to come out small); if that length is above the cap, replicas of
    the cap's length are added, as many as carry the same cycles. While they are not converged
    or disagree, the memory is as long as the runs: they go on (the rule looks again at
    LOOK_GROWTH times their length) while they can still double within the cap, then replicas are
    added as their scatter needs, R (error / target)^2 (uncertainty.plan_replicas' rule). Added
    replicas at most double them at a time (a projection from short runs is rough). Never more
    than max_replicas: beyond, 'cap', once every replica has ended where it could not go on (its
    cap, or near it), or at once where HOPELESS times that many would be needed. Replicas that all
    ended short of that (a Slurm task ends its replica where the rule judges while its siblings
    wait for the node) are followed by new replicas, never judged as if at their cap."""
    r = point.replicas
    ended = list(ended)
    cap = target.max_cycles
    first = target.min_cycles(floor)
    if r < target.replicas:
        return Decision("add", target.replicas, f"{r} of {target.replicas} replicas started", first)
    short = [
        k for k, (run, done) in enumerate(zip(point.runs, ended)) if not done and run.cycles < first
    ]
    if short:
        return Decision("wait", r, f"replicas {short} have not run {first} cycles yet", first)
    everyone_ended = all(ended)
    shortest = (
        min(run.cycles for run, done in zip(point.runs, ended) if not done)
        if not everyone_ended
        else cap
    )
    again = min(cap, max(shortest + 1, math.ceil(shortest * LOOK_GROWTH)))
    if point.overall is None or len(point.estimated) < r:
        if everyone_ended:
            return Decision("cap", r, "a replica ended without an estimate")
        return Decision("wait", r, "a replica has no estimate yet", again)
    checks = _checks(point, target)
    if all(c.converged and c.error <= t for c, t, _ in checks):
        return Decision("stop", r, f"error {point.overall.error:.3g} <= target {target.error:.3g}")
    comb, goal, what = max(checks, key=lambda x: x[0].error / x[1])
    runs = point.estimated
    start = float(np.mean([run.overall.start for run in runs]))
    measured = float(np.mean([run.overall.n for run in runs]))
    grow = (comb.error / goal) ** 2
    longest = max(run.cycles for run in point.runs)
    if comb.converged and comb.consistent:
        need = start + measured * grow
        # replicas that all ended before the length they need (a Slurm task ends its replica
        # where the rule judges while its siblings wait for the node) cannot go on: new ones can
        early = need <= cap
        if early and not everyone_ended:
            look = min(cap, max(again, math.ceil(need)))
            return Decision(
                "wait",
                r,
                f"{what}: error {comb.error:.3g}; {look} cycles each reach {goal:.3g}",
                look,
            )
        wanted, per = math.ceil(r * (need - start) / max(cap - start, 1.0)), cap
        why = f"{what}: {need:.0f} cycles each would be needed, " + (
            f"the replicas ended at {longest}" if early else f"above the cap {cap}"
        )
    else:
        early = 2 * longest <= cap
        if early and not everyone_ended:
            return Decision(
                "wait",
                r,
                f"{what}: {comb.reason or 'not converged'}; the replicas go on ({longest} cycles)",
                again,
            )
        wanted, per = math.ceil(r * grow), longest
        why = f"{what}: {comb.reason or 'not converged'} at {longest} cycles"
    wanted = max(wanted, r + 1)
    clearly = wanted > HOPELESS * target.max_replicas
    # every replica ended where it could not go on (at or near its cap): more of the same length
    # are all that is left
    stuck = everyone_ended and not early
    if wanted > target.max_replicas and (stuck or clearly or r >= target.max_replicas):
        return Decision(
            "cap",
            r,
            f"unreachable within the caps: {what} error {comb.error:.3g} > target {goal:.3g}; "
            f"{why}; {wanted} replicas of {per} cycles needed > --max-replicas {target.max_replicas}",
        )
    # a projection from short runs is rough: at most double the replicas at a time, and look
    # again once the new ones have run their first cycles
    more = min(wanted, 2 * r, target.max_replicas)
    return Decision("add", more, f"{why}: {wanted} replicas projected, {more} now", first)


@dataclass(frozen=True)
class Replay:
    """What a target-error point did on series recorded in advance: its estimate as the rule
    judged it when it stopped the replicas (or at their caps), the cycles each replica ran (the
    block after a stop included), the decisions it took at its looks (the replicas' lengths,
    Decision), and how it ended ('target', 'cap')."""

    point: PointEstimate
    lengths: tuple
    decisions: tuple
    stopped_by: str


def replay(pool, target: Target, floor: int, block=BLOCK_CYCLES) -> Replay:
    """The target rule run on recorded series (pool: one Series per replica, in replica order,
    each at least as long as the cap or as what the rule asks of it) as the live driver runs it:
    the replicas advance together, a block of cycles at a time; the rule looks (decide) once the
    point's cycles have grown by LOOK_GROWTH; a replica ends at its cap, and every replica at the
    block end after a stop. The engines make this exact: a run ended at cycle C is, up to C, the
    run of any length, so each replica here is the head of its recorded series."""
    pool = list(pool)
    lengths = [0] * target.replicas
    ended = [False] * target.replicas
    decisions, look = [], target.min_cycles(floor)
    while True:
        for k in range(len(lengths)):
            if not ended[k]:
                lengths[k] = min(lengths[k] + block, target.max_cycles)
                ended[k] = lengths[k] >= target.max_cycles
        if any(n > pool[k].cycles for k, n in enumerate(lengths)):
            raise ValueError("pool: a recorded series is shorter than the rule asks")
        if not all(e or n >= look for n, e in zip(lengths, ended)):
            continue
        point = combine(run_estimate(pool[k].head(n), floor) for k, n in enumerate(lengths))
        decision = decide(point, ended, target, floor)
        decisions.append((tuple(lengths), decision))
        look = decision.look
        if decision.action in ("stop", "cap"):
            for k in range(len(lengths)):
                if not ended[k]:
                    lengths[k] = min(lengths[k] + block, target.max_cycles)
            stopped_by = "target" if decision.action == "stop" else "cap"
            return Replay(point, tuple(lengths), tuple(decisions), stopped_by)
        if decision.action == "add":
            if decision.replicas > len(pool):
                raise ValueError(f"pool: {decision.replicas} replicas asked, {len(pool)} recorded")
            lengths += [0] * (decision.replicas - len(lengths))
            ended += [False] * (decision.replicas - len(ended))
