# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The errors analysis/uncertainty.py reports for one run of the kernel against the scatter of
independent runs (seeds): a run whose estimate is converged must report an error that agrees
with the seed-to-seed standard deviation within the sampling uncertainty of the ensemble;
a run that cannot must say it is not converged; where the runs' memory is longer than the runs
(take-off with narrow gaps), the replicas must report that they disagree. A cheap point by
default, the paper's protocol at take-off and at a strong flow behind the `long` marker
(docs/errors.md has the table)."""

import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from scipy import stats

from analysis import engines, results, uncertainty


def ensemble(tmp_path, params, cycles, floor, seeds=range(1, 9)):
    """settled_mean of the per-cycle series (one block per cycle) of one run per seed, two
    kernels at a time."""
    kernel = engines.get("reference")
    if kernel.missing():
        pytest.skip(kernel.missing())

    def one(seed):
        out = tmp_path / f"seed{seed}"
        opts = dict(params, cycles=cycles, equilibrate=0, blocks=cycles, seed=seed, strata="no")
        kernel.run_scene(opts, out).check()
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
