#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The evidence for analysis/uncertainty.py on the real model: seed ensembles of the kernel at
the paper's protocol length, each run's per-cycle series (one block per cycle, nothing
discarded by the engine), and for every point the seed-to-seed scatter of the run values against
the errors each run reports, by the new estimator and by the old 10-block error (the mean of 10
block means after 100 discarded cycles); then long runs at take-off against their ensembles. Prints the
tables of docs/errors.md. Runs are kept in --work and reused (a finished summary of the same
command is not run again)."""

import argparse
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
from scipy import stats

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines, results, uncertainty  # noqa: E402

POINTS = {
    "take-off": dict(h=4, f=0.4, s=20),
    "take-off, s = 40": dict(h=4, f=0.4, s=40),
    "above take-off": dict(h=4, f=0.45, s=20),
    "thick layer": dict(h=10, f=0.5, s=20),
    "strong flow": dict(h=6, f=0.6, s=20),
}
OLD_DISCARD, OLD_BLOCKS = 100, 10
LONG_SEED = 101  # apart from the ensembles' seeds
LONG_RUNS = {"take-off": 10000, "take-off, s = 40": 20000}  # cycles


def command(params, cycles, seed, width, out):
    """The kernel's command for one run whose every block is one cycle."""
    exe = engines.paths()["reference"]
    opts = dict(params, width=width, cycles=cycles, equilibrate=0, blocks=cycles, seed=seed)
    return ["nice", "-n", "15", exe] + [f"--{k}={v}" for k, v in opts.items()] + [f"--out={out}"]


def run(cmd, out: Path):
    """Run cmd into out unless a finished run of the same command is there; its summary."""
    stamp = out / "command.json"
    if stamp.exists() and json.loads(stamp.read_text()) == cmd[3:-1]:
        s = results.Summary.load(out)
        if s.finished:
            return s
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "stdout", "w") as log:
        done = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    if done.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed (exit {done.returncode}), see {out}/stdout")
    stamp.write_text(json.dumps(cmd[3:-1]))
    return results.Summary.load(out)


def levels(out: Path):
    """Per-cycle level series from strata.dat: (sums, counts), arrays [cycle, level] of the mean
    count per step times the level flow, and the mean count per step (the steps per cycle are
    the same in every cycle, so their ratio is the level flow)."""
    sums, counts, rows = [], [], []
    for line in (out / "strata.dat").read_text().splitlines():
        if line.startswith("#"):
            continue
        f = line.split()
        if len(f) == 3:
            if rows:
                sums.append([r[0] for r in rows])
                counts.append([r[1] for r in rows])
            rows = []
        else:
            rows.append((float(f[2]) * float(f[3]), float(f[2])))
    sums.append([r[0] for r in rows])
    counts.append([r[1] for r in rows])
    return np.array(sums), np.array(counts)


def old_estimate(series):
    """The old protocol's value and block error: 10 block means after 100 discarded cycles."""
    blocks = np.asarray(series[OLD_DISCARD:]).reshape(OLD_BLOCKS, -1).mean(axis=1)
    return float(blocks.mean()), float(blocks.std(ddof=1) / math.sqrt(OLD_BLOCKS))


def ratio_interval(r, q=0.95):
    """The interval of (sample std / true std) over r samples at probability q (chi-square)."""
    lo, hi = stats.chi2.ppf([(1 - q) / 2, (1 + q) / 2], r - 1)
    return math.sqrt(lo / (r - 1)), math.sqrt(hi / (r - 1))


def scatter_row(name, values, errors, flags=None):
    """seed-to-seed std of the values against the rms of the errors each run reports."""
    std = float(np.std(values, ddof=1))
    rms = float(np.sqrt(np.mean(np.square(errors))))
    conv = "" if flags is None else f"  converged {sum(flags)}/{len(flags)}"
    return f"  {name:<22s} mean {np.mean(values):+.5f}  std {std:.5f}  error {rms:.5f}  ratio {std / rms:5.2f}{conv}"


def ensemble(name, params, seeds, cycles, width, work, pool):
    outs = [work / name.replace(" ", "_").replace(",", "") / f"seed{seed}" for seed in seeds]
    cmds = [command(params, cycles, seed, width, out) for seed, out in zip(seeds, outs)]
    summaries = list(pool.map(run, cmds, outs))
    series = [np.array(s.block_values) for s in summaries]
    old = [old_estimate(x) for x in series]
    new = [uncertainty.settled_mean(x) for x in series]
    lo, hi = ratio_interval(len(seeds))
    print(f"\n{name}: {params}, width {width}, {cycles} cycles, seeds {seeds[0]}-{seeds[-1]}")
    print(f"  (std / error of {len(seeds)} honest runs lies in [{lo:.2f}, {hi:.2f}] at 95 %)")
    print(scatter_row("old 10-block error", [o[0] for o in old], [o[1] for o in old]))
    print(
        scatter_row(
            "new estimate",
            [e.mean for e in new],
            [e.error for e in new],
            [e.converged for e in new],
        )
    )
    print(
        "  per run: start "
        + " ".join(str(e.start) for e in new)
        + "; tau "
        + " ".join(f"{e.tau:.1f}" for e in new)
        + "; n/tau "
        + " ".join(f"{e.n / e.tau:.0f}" for e in new)
    )
    for e in new:
        if not e.converged:
            print(f"    unconverged: {e.reason}")
    comb = uncertainty.combine_replicas(new)
    print(
        f"  replicas combined: {comb.value:+.5f} +- {comb.error:.5f}  chi2/dof {comb.chi2 / comb.dof:.2f}"
        f" (p {comb.p_value:.2g}), converged {comb.converged}{'; ' + comb.reason if comb.reason else ''}"
    )
    # a level's flow: the level with the most grains, by the ratio estimator
    lv = [levels(out) for out in outs]
    busiest = int(np.argmax(lv[0][1].mean(axis=0)))
    ratio = [
        uncertainty.ratio_error(s[e.start :, busiest], c[e.start :, busiest])
        for (s, c), e in zip(lv, new)
    ]
    print(
        scatter_row(
            f"level {busiest} (ratio)",
            [r.mean for r in ratio],
            [r.error for r in ratio],
            [r.converged for r in ratio],
        )
    )
    return series, new, comb


def long_run(name, seed, cycles, width, work, pool):
    """A long run, started at once (a future of its summary): it takes the longest."""
    out = work / name.replace(" ", "_").replace(",", "") / f"long{cycles}_seed{seed}"
    return pool.submit(run, command(POINTS[name], cycles, seed, width, out), out)


def long_report(name, seed, cycles, width, summary, ensemble_comb):
    params = POINTS[name]
    x = np.array(summary.block_values)
    full = uncertainty.settled_mean(x)
    first = uncertainty.settled_mean(x[:1000])
    print(f"\nlong run: {params}, width {width}, {cycles} cycles, seed {seed}")
    for label, e in (("full series", full), ("its first 1000 cycles", first)):
        print(
            f"  {label:<22s} {e.mean:+.5f} +- {e.error:.5f}  start {e.start}  tau {e.tau:.1f}"
            f"  n/tau {e.n / e.tau:.0f}  converged {e.converged}"
            + (f"  ({e.reason})" if e.reason else "")
        )
    windows = x[: cycles // 1000 * 1000].reshape(-1, 1000).mean(axis=1)
    print("  1000-cycle window means: " + " ".join(f"{w:+.4f}" for w in windows))
    if ensemble_comb is not None:
        diff = full.mean - ensemble_comb.value
        print(
            f"  ensemble of 1000-cycle runs: {ensemble_comb.value:+.5f} +- {ensemble_comb.error:.5f};"
            f" long - ensemble = {diff:+.5f}"
            f" = {diff / math.hypot(full.error, ensemble_comb.error):+.2f} combined errors"
        )


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=8, help="seeds per point (1..N)")
    ap.add_argument("--cycles", type=int, default=1000)
    ap.add_argument("--width", type=float, default=90)
    ap.add_argument("--no-long", action="store_true", help=f"without the long runs {LONG_RUNS}")
    ap.add_argument("--points", nargs="*", default=list(POINTS), choices=list(POINTS))
    ap.add_argument("--work", type=Path, default=Path("runs/error_ensembles"))
    ap.add_argument("--jobs", type=int, default=2, help="kernel processes at once")
    args = ap.parse_args()
    seeds = list(range(1, args.seeds + 1))
    os.makedirs(args.work, exist_ok=True)
    with ThreadPoolExecutor(args.jobs) as pool:
        longs = {
            n: long_run(n, LONG_SEED, cycles, args.width, args.work, pool)
            for n, cycles in ({} if args.no_long else LONG_RUNS).items()
        }
        found = {
            n: ensemble(n, POINTS[n], seeds, args.cycles, args.width, args.work, pool)
            for n in args.points
        }
        for n, future in longs.items():
            comb = found[n][2] if n in found else None
            long_report(n, LONG_SEED, LONG_RUNS[n], args.width, future.result(), comb)


if __name__ == "__main__":
    main()
