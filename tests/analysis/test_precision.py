# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""analysis/precision.py on series with a known truth: the replicas' seeds, a run's series and
estimates, a point's combination and the cycles it needs, bad targets, each branch of the target
rule, and the rule replayed on white noise and on correlated series: it stops where the error
first reaches the target, never past its caps, and the values it stops at scatter as their
errors say (all seeded)."""

import math

import numpy as np
import pytest
from scipy import signal, stats

from analysis import precision as p
from analysis import uncertainty as u


def white(n, seed, sd=1.0, mean=0.0, levels=0):
    """A Series of n cycles of white-noise flow (count 1 per cycle: the flow is sum_vx) and
    `levels` levels of white-noise sums over a constant count of 2."""
    rng = np.random.default_rng(seed)
    flow = mean + sd * rng.standard_normal(n)
    sums = 2.0 * (mean + sd * rng.standard_normal((n, levels)))
    return p.Series(flow, sums, np.full((n, levels), 2.0), np.ones(n), grains=10)


def correlated(n, seed, phi=0.7):
    """A Series whose flow is AR(1) (unit noise) under the anticorrelated increments of a
    rocking layer: the kind of memory the model's flow has."""
    rng = np.random.default_rng(seed)
    e = rng.standard_normal(n + 1)
    a = rng.standard_normal(n)
    a[0] /= math.sqrt(1.0 - phi**2)
    flow = (e[1:] - 0.7 * e[:-1]) + 0.3 * signal.lfilter([1.0], [1.0, -phi], a)
    return p.Series(flow, np.zeros((n, 0)), np.zeros((n, 0)), np.ones(n), grains=10)


# ---------------------------------------------------------------------------------------------
# seeds and series


def test_replica_seeds_are_the_points_then_distinct_draws_in_the_decks_range():
    seeds = [p.replica_seed(12345, k) for k in range(40)]
    assert seeds[0] == 12345 and len(set(seeds)) == 40
    assert all(p.SEEDS[0] <= s <= p.SEEDS[1] for s in seeds)
    assert seeds == [p.replica_seed(12345, k) for k in range(40)]  # deterministic
    assert p.replica_seed(12346, 1) != seeds[1]  # another point's seed, other replicas


def test_a_series_from_the_engines_table():
    columns = ["sum_vx", "count", "sum_vx_0", "count_0", "sum_vx_1", "count_1", "count_above"]
    table = np.array(
        [[10.0, 100.0, 1.0, 20.0, 4.0, 30.0, 0.0], [-5.0, 100.0, 0.0, 0.0, 3.0, 10.0, 1.0]]
    )
    s = p.Series.from_table(table, columns, grains=50)
    assert s.flow.tolist() == [0.1, -0.05] and s.cycles == 2 and s.grains == 50
    assert s.level_sums.tolist() == [[1.0, 4.0], [0.0, 3.0]]
    assert s.level_counts.tolist() == [[20.0, 30.0], [0.0, 10.0]]
    assert s.head(1).flow.tolist() == [0.1] and s.head(1).level_counts.shape == (1, 2)
    with pytest.raises(ValueError, match="no column count"):
        p.Series.from_table(table[:, :1], ["sum_vx"], 50)
    with pytest.raises(ValueError, match="counts no grain-steps"):
        p.Series.from_table([[1.0, 0.0]], ["sum_vx", "count"], 50)


def test_a_run_too_short_has_no_estimate_and_says_why():
    e = p.run_estimate(white(101, 1), floor=100)
    assert e.overall is None and "101 cycles: fewer than the 100 discarded + 2" in e.reason


def test_a_runs_levels_are_ratio_estimates_from_the_overall_start():
    s = white(2000, 2, sd=0.1, mean=0.3, levels=2)
    e = p.run_estimate(s, floor=100)
    start = e.overall.start
    assert start >= 100 and e.overall.n == 2000 - start
    for l in (0, 1):
        ref = u.ratio_error(s.level_sums[start:, l], s.level_counts[start:, l])
        assert e.levels[l].mean == ref.mean and e.levels[l].error == ref.error
        assert e.levels[l].start == start
        assert e.grains[l] == pytest.approx(2.0 * 10)  # count 2 per cycle over a count of 1
    assert abs(e.levels[0].mean - 0.3) < 5 * e.levels[0].error


# ---------------------------------------------------------------------------------------------
# a point


def test_one_run_is_labelled_as_such_and_replicas_combine():
    runs = [p.run_estimate(white(1100, k, sd=0.5), floor=100) for k in range(4)]
    one = p.combine(runs[:1])
    assert one.error_from == "one run" and one.overall.error == runs[0].overall.error
    four = p.combine(runs)
    assert four.error_from == "replicas" and four.replicas == 4
    assert four.cycles == 4 * 1100 and four.start == max(r.overall.start for r in runs)
    # white noise of sd 0.5: the error of ~4000 cycles is about 0.5 / sqrt(4000), never below
    # (the Birge factor only widens it)
    within = 0.5 / math.sqrt(sum(r.overall.n for r in runs))
    assert 0.85 * within < four.overall.error < 2.5 * within
    # the cycles for an error: the starts plus the measured cycles x (error / target)^2
    measured = sum(r.overall.n for r in runs)
    starts = sum(r.overall.start for r in runs)
    need = four.cycles_needed(four.overall.error / 2)
    assert need == pytest.approx(starts + 4 * measured)
    with pytest.raises(ValueError, match="positive finite"):
        four.cycles_needed(0.0)


def test_the_flag_says_what_is_doubtful():
    runs = [p.run_estimate(white(1100, k), floor=100) for k in range(4)]
    good = p.combine(runs)
    assert p.flag(good) == "" and p.flag(good, "cap") == "cap reached"
    # a replica far off: the replicas disagree
    off = p.run_estimate(white(1100, 9, mean=1.0), floor=100)
    bad = p.combine(runs[:3] + [off])
    assert "replicas disagree" in p.flag(bad)
    short = p.combine([p.run_estimate(white(130, 1), floor=100)])
    assert "not converged" in p.flag(short)
    assert p.flag(p.combine([p.RunEstimate(0, None, {}, {}, "none")])) == "no estimate"
    # no flow below take-off: round-off zeros of different seeds scatter beyond their round-off
    # errors, yet they agree (the layer stays down in every replica)
    zeros = [p.run_estimate(white(1100, k, sd=1e-12, mean=3e-10 * k), floor=100) for k in range(4)]
    assert not p.combine(zeros).overall.consistent and p.flag(p.combine(zeros)) == ""


# ---------------------------------------------------------------------------------------------
# targets


@pytest.mark.parametrize(
    "target, message",
    [
        (p.Target(0.0), "--target-error 0.0: the error to reach must be a positive finite"),
        (p.Target(-0.01), "--target-error -0.01"),
        (p.Target(math.nan), "--target-error nan"),
        (p.Target(math.inf), "--target-error inf"),
        (p.Target(True), "--target-error True"),
        (p.Target("0.01"), "--target-error '0.01'"),
        (p.Target(0.01, level_error=0.0), "--target-level-error 0.0"),
        (p.Target(0.01, replicas=0), "--replicas 0: must be between 1 and --max-replicas 16"),
        (p.Target(0.01, replicas=5, max_replicas=4), "--replicas 5"),
        (p.Target(0.01, max_cycles=250), "--max-cycles 250: a replica runs at least"),
    ],
)
def test_bad_targets_are_refused_naming_the_option(target, message):
    with pytest.raises(ValueError) as e:
        p.check(target, floor=100)
    assert message in str(e.value)


def test_a_target_that_fits_passes():
    p.check(p.Target(0.0065), floor=100)
    p.check(p.Target(0.01, level_error=0.02, max_cycles=300), floor=100)


# ---------------------------------------------------------------------------------------------
# the rule, branch by branch


def run(mean=0.0, error=0.01, measured=500, start=100, converged=True, levels=None):
    """A run's estimate made by hand: its overall flow mean +- error over `measured` cycles after
    `start` (levels: {level: (mean, error, grains)})."""

    def estimate(m, e):
        return u.Estimate(m, e, 1.0, measured, measured, e / 4, converged, "", 1.0, 8, start)

    levels = levels or {}
    return p.RunEstimate(
        start + measured,
        estimate(mean, error),
        {l: estimate(m, e) for l, (m, e, _) in levels.items()},
        {l: g for l, (_, _, g) in levels.items()},
    )


def point_of(*runs):
    return p.combine(runs)


def test_the_rule_starts_its_replicas_and_waits_for_their_first_cycles():
    t = p.Target(0.01, max_cycles=3000)
    d = p.decide(point_of(run(), run()), [False, False], t, floor=100)
    assert (d.action, d.replicas) == ("add", 4)
    d = p.decide(point_of(run(), run(), run(), run(measured=150)), [False] * 4, t, floor=100)
    assert d.action == "wait" and d.look == 300 and "[3]" in d.reason


def test_the_rule_stops_once_the_error_is_reached():
    pt = point_of(*[run(error=0.01)] * 4)  # combined: 0.005
    assert p.decide(pt, [False] * 4, p.Target(0.0051, max_cycles=3000), floor=100).action == "stop"
    assert p.decide(pt, [False] * 4, p.Target(0.0049, max_cycles=3000), floor=100).action == "wait"


def test_the_rule_waits_for_the_length_the_error_needs_then_looks_again():
    pt = point_of(*[run(error=0.01)] * 4)  # 0.005 after 500 measured cycles each
    d = p.decide(pt, [False] * 4, p.Target(0.0025, max_cycles=3000), floor=100)
    assert d.action == "wait" and d.look == 100 + 500 * 4  # (0.005 / 0.0025)^2 = 4


def test_the_rule_adds_replicas_when_the_cap_is_too_short_and_gives_up_beyond_its_caps():
    pt = point_of(*[run(error=0.01)] * 4)
    # 2000 cycles each needed, the cap leaves 900: 4 x 2000 / 900 = 8.9 replicas of the cap,
    # doubled at most at a time
    d = p.decide(pt, [False] * 4, p.Target(0.0025, max_cycles=1000), floor=100)
    assert (d.action, d.replicas) == ("add", 8) and "9 replicas projected, 8 now" in d.reason
    d = p.decide(
        point_of(*[run(error=0.01)] * 8), [False] * 8, p.Target(0.0025, max_cycles=1000), 100
    )
    assert (d.action, d.replicas) == ("add", 9)  # 8 replicas: 4.4 needed, one more at least
    # more than the allowed replicas: they go on to their cap first, unless far more are needed
    short = p.decide(pt, [False] * 4, p.Target(0.002, max_cycles=1000), floor=100)
    assert (short.action, short.replicas) == ("add", 8)  # 14 projected: allowed, doubled
    over = p.decide(pt, [False] * 4, p.Target(0.0016, max_cycles=1000), floor=100)
    assert over.action == "add"  # 22 projected > 16, not 4 x 16: wait for the cap
    assert p.decide(pt, [True] * 4, p.Target(0.0016, max_cycles=1000), floor=100).action == "cap"
    far = p.decide(pt, [False] * 4, p.Target(0.0008, max_cycles=1000), floor=100)
    assert far.action == "cap" and "unreachable within the caps" in far.reason
    assert "87 replicas of 1000 cycles needed > --max-replicas 16" in far.reason


def test_replicas_that_disagree_go_on_while_they_can_double_then_more_are_added():
    t = p.Target(0.02, max_cycles=3000)
    runs = [run(0.0), run(0.0), run(0.0), run(0.1)]  # 10 errors apart
    pt = point_of(*runs)
    assert not pt.overall.consistent
    d = p.decide(pt, [False] * 4, t, floor=100)
    assert d.action == "wait" and d.look == 720  # LOOK_GROWTH x 600 cycles
    late = point_of(*[run(r.overall.mean, measured=1500) for r in runs])
    d = p.decide(late, [False] * 4, t, floor=100)
    grow = (late.overall.error / 0.02) ** 2
    assert d.action == "add" and d.replicas == min(max(math.ceil(4 * grow), 5), 8)


def test_replicas_that_all_ended_early_are_followed_by_new_ones_not_capped():
    # 4 replicas ended at their first look (202 cycles; a Slurm task ends its own there while its
    # siblings wait for the node), disagreeing: 22 replicas of that length would be needed, more
    # than 16, but longer ones can still run, so the rule adds replicas; at their cap it gives up
    t = p.Target(0.05, max_cycles=3000)
    runs = [run(m, error=0.01, measured=102) for m in (0.0, 0.15, 0.3, -0.15)]
    d = p.decide(point_of(*runs), [True] * 4, t, floor=100)
    assert (d.action, d.replicas) == ("add", 8) and "22 replicas projected" in d.reason
    late = [run(r.overall.mean, error=0.01, measured=2900) for r in runs]
    d = p.decide(point_of(*late), [True] * 4, t, floor=100)
    assert d.action == "cap" and "replicas of 3000 cycles needed > --max-replicas 16" in d.reason
    # converged and agreeing, ended before the length the error needs: more replicas, and the
    # reason says where they ended
    short = [run(error=0.12, measured=102)] * 4  # combined 0.06
    d = p.decide(point_of(*short), [True] * 4, t, floor=100)
    assert d.action == "add" and "the replicas ended at 202" in d.reason


def test_every_replica_at_its_cap_without_the_target_adds_replicas():
    pt = point_of(*[run(error=0.01, measured=600)] * 4)
    d = p.decide(pt, [True] * 4, p.Target(0.004, max_cycles=700), floor=100)
    assert (d.action, d.replicas) == ("add", math.ceil(4 * (0.005 / 0.004) ** 2))  # 7


def test_a_level_target_holds_the_levels_with_grains():
    levels = {0: (0.1, 0.01, 20.0), 1: (0.2, 0.5, 1.0)}  # level 1: one grain, not held
    pt = point_of(*[run(error=0.01, levels=levels)] * 4)
    assert p.decide(pt, [False] * 4, p.Target(0.006, max_cycles=3000), floor=100).action == "stop"
    held = p.Target(0.006, level_error=0.004, max_cycles=9000)
    d = p.decide(pt, [False] * 4, held, floor=100)
    assert d.action == "wait" and "level 0" in d.reason
    assert p.decide(pt, [False] * 4, p.Target(0.006, level_error=0.006), floor=100).action == "stop"


# ---------------------------------------------------------------------------------------------
# the rule replayed


def test_on_white_noise_the_rule_stops_where_the_error_reaches_the_target():
    """White noise of sd 1: the error reaches 0.02 at 2500 measured cycles in all, 0.01 at
    10 000 (4 replicas run at least 200 each). Over 20 points the median length is that, each
    stop was decided at an error at most the target, after a few looks."""
    for target, cycles in ((0.02, 2500), (0.01, 10000)):
        lengths = []
        for j in range(20):
            pool = [white(3000, 100 * j + k) for k in range(16)]
            r = p.replay(pool, p.Target(target, max_cycles=3000), floor=100)
            assert r.stopped_by == "target" and r.point.overall.error <= target
            assert r.decisions[-1][1].action == "stop" and len(r.decisions) <= 6
            assert all(n <= 3000 for n in r.lengths)
            lengths.append(sum(n - 100 for n in r.lengths))
        # the Birge ratio of 4 replicas (3 degrees of freedom) times Student's factor widens the
        # error about half the time: the rule pays for that check with longer runs
        assert 0.8 * cycles < np.median(lengths) < 3.0 * cycles, (target, lengths)
    # far below what 16 replicas of the cap can reach: the cap, with its reason
    r = p.replay(pool, p.Target(0.001, max_cycles=3000), floor=100)
    assert r.stopped_by == "cap" and r.decisions[-1][1].action == "cap"
    assert "unreachable" in r.decisions[-1][1].reason


def test_a_dead_point_stops_at_the_minimum_length():
    still = [p.Series(np.zeros(3000), np.zeros((3000, 0)), np.zeros((3000, 0)), np.ones(3000), 10)]
    r = p.replay(still * 4, p.Target(0.001, max_cycles=3000), floor=100)
    assert r.stopped_by == "target" and r.point.overall.error == 0.0
    assert max(r.lengths) <= p.Target(0.001).min_cycles(100) + 2 * p.BLOCK_CYCLES


def test_the_values_the_rule_stops_at_scatter_as_their_errors_say():
    """Correlated series (tau ~ 6 cycles): 120 points run to the target by the rule; the scatter
    of their values about the truth (0) against the errors they report: the rms of value / error
    within the range 120 honest points give (chi-square, 99 %) widened by the 10 % the estimator
    itself may be off, and the errors all at most the target."""
    z, errors = [], []
    for j in range(120):
        pool = [correlated(2500, 1000 * j + k) for k in range(8)]
        r = p.replay(pool, p.Target(0.03, max_cycles=2500), floor=100)
        c = r.point.overall
        z.append(c.value / c.error)
        errors.append(c.error)
        assert r.stopped_by == "target" and c.error <= 0.03
    m = len(z)
    rms = math.sqrt(np.mean(np.square(z)))
    lo, hi = (math.sqrt(stats.chi2.ppf(q, m) / m) for q in (0.005, 0.995))
    print(f"rms of value / error over {m} points: {rms:.3f}, allowed [{lo:.3f}, {hi:.3f}]")
    assert 0.9 * lo < rms < 1.1 * hi, (rms, lo, hi)
