# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis reproduce | figure NAME: the paper's figures (and the ones beyond it) from
sweeps of the scene deck.

    python3 -m analysis reproduce [--full] [--engine launcher|plugin[:YEAR]|reference] [--workers 2]
    python3 -m analysis figure fig2 [--full] ...

Each figure is one resumable sweep into OUT/sweeps/NAME, run in this process by the sweep
command's core and local backend (analysis/sweep/), then a picture OUT/figures/NAME.png with the
plotted numbers beside it (NAME.csv). The default fidelity
is reduced (short runs, coarse grids: the whole set in about half an hour on 2 cores); --full
uses the paper's protocol (1000 cycles, 100 discarded, 10 blocks) and finer grids; the reduced run
prints the estimated cost of --full from its own measured cost per grain-step. Rerunning resumes.

    fig1  snapshot of part of a system with s = 40 and arrows for the stratified flow
    fig2  contours of the overall flow against f and s, h = 4 (interval 0.013)
    fig3  the same for h = 10
    fig4  contours of the flow against s and h at f = 0.5
    fig5  v(z) profiles at h = 8 for several s and f (one panel per f), with block errors
    fig6  the same at h = 12
    no_rotation  fig2 with gamma_s = 0 (no tangential force: the paper's variant)
    controls     mirrored, symmetric and flat bases against the sawtooth (s = 10, h = 4)
    gamma        the flow against Gamma = A (2 pi f)^2 / g, across the take-off threshold
"""

import argparse
import csv
import itertools
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from analysis import cost, engines, figures, parameters, plots
from analysis.results import Summary
from analysis.sweep import core, local, slurm
from analysis.sweep.grid import EXIT_BAD_INPUT, UsageError, parse_values

PROTOCOLS = {
    "tiny": dict(cycles=6, equilibrate=2, blocks=2, width=20),
    "reduced": dict(cycles=200, equilibrate=40, blocks=10),
    "full": dict(cycles=1000, equilibrate=100, blocks=10),
}
PROFILE_PROTOCOLS = {
    "tiny": dict(cycles=6, equilibrate=2, blocks=2, width=20),
    "reduced": dict(cycles=400, equilibrate=50, blocks=10),
    "full": dict(cycles=1000, equilibrate=100, blocks=10),
}


# levels holding fewer grains on average are left out of the profiles (their errors are huge)
PROFILE_MIN_COUNT = 2.0


@dataclass
class Figure:
    name: str
    title: str
    grids: dict  # fidelity -> {variable: spec}
    fixed: dict  # common values
    style: str  # contour | profiles | snapshot | controls | gamma
    axes: tuple = ()
    profile: bool = False  # needs per-level bookkeeping and the longer protocol
    extra: dict = field(default_factory=dict)

    def protocol(self, fidelity):
        return (PROFILE_PROTOCOLS if self.profile else PROTOCOLS)[fidelity]


FS_GRID = {
    "tiny": {"f": "0.9,1.0", "s": "5,10"},
    "reduced": {"f": "0.3:0.7:0.1", "s": "5,10,15,20,30,40,45"},
    "full": {"f": "0.3:0.7:0.05", "s": "5,10,15,20,25,30,35,40,45"},
}
# the paper's Figs. 5 and 6 show "several sets of f and s values"; one panel per f
PROFILE_FS = {
    "tiny": {"f": "0.5", "s": "10,40"},
    "reduced": {"f": "0.5", "s": "10,20,30,40"},
    "full": {"f": "0.4,0.5,0.6", "s": "10,15,20,25,30,40"},
}

FIGURES = {
    f.name: f
    for f in [
        Figure(
            "fig1",
            "Fig. 1: part of a system with s = 40 (h = 8, f = 0.5), stratified flow",
            {k: {"s": "40"} for k in PROTOCOLS},
            dict(h=8, f=0.5, image="yes"),
            "snapshot",
            profile=True,
        ),
        Figure(
            "fig2",
            "Fig. 2: overall flow against f and s, h = 4",
            FS_GRID,
            dict(h=4, strata="no"),
            "contour",
            axes=("f", "s"),
        ),
        Figure(
            "fig3",
            "Fig. 3: overall flow against f and s, h = 10",
            FS_GRID,
            dict(h=10, strata="no"),
            "contour",
            axes=("f", "s"),
        ),
        Figure(
            "fig4",
            "Fig. 4: overall flow against s and h, f = 0.5",
            {
                "tiny": {"s": "5,10", "h": "1,2"},
                "reduced": {"s": "5,10,20,30,40", "h": "1,2,4,6,8,12,16"},
                "full": {"s": "5:45:5", "h": "1:16:1"},
            },
            dict(f=0.5, strata="no"),
            "contour",
            axes=("s", "h"),
        ),
        Figure(
            "fig5",
            "Fig. 5: stratified flow v(z), h = 8",
            PROFILE_FS,
            dict(h=8),
            "profiles",
            profile=True,
        ),
        Figure(
            "fig6",
            "Fig. 6: stratified flow v(z), h = 12",
            PROFILE_FS,
            dict(h=12),
            "profiles",
            profile=True,
        ),
        Figure(
            "no_rotation",
            "No rotation (gamma_s = 0): overall flow against f and s, h = 4",
            {
                "tiny": FS_GRID["tiny"],
                "reduced": {"f": "0.3:0.7:0.1", "s": "5,10,20,30,40"},
                "full": FS_GRID["full"],
            },
            dict(h=4, gamma_s=0, strata="no"),
            "contour",
            axes=("f", "s"),
        ),
        Figure(
            "controls",
            "Controls: sawtooth, mirrored, symmetric and flat bases (s = 10, h = 4, f = 0.5)",
            {k: {"base": "sawtooth,symmetric,flat", "mirror": "no,yes"} for k in PROTOCOLS},
            dict(s=10, h=4, f=0.5, strata="no"),
            "controls",
        ),
        Figure(
            "gamma",
            "Overall flow against Gamma (h = 4)",
            {
                "tiny": {"f": "0.3,1.0", "s": "10"},
                "reduced": {"f": "0.2:0.8:0.05", "s": "10,40"},
                "full": {"f": "0.2:0.8:0.025", "s": "10,20,40"},
            },
            dict(h=4, strata="no"),
            "gamma",
        ),
    ]
}


def run_sweep(fig: Figure, fidelity, out: Path, engine: engines.Engine, workers):
    """Runs (or resumes) the figure's sweep into out on this machine, as the sweep command does:
    its exit status and the rows of its results table (store.result_row: the parameters as
    canonical strings, the numbers as numbers)."""
    fixed = {**fig.fixed, **fig.protocol(fidelity)}
    try:
        sweep = core.build_sweep(out, engine, fig.grids[fidelity].items(), fixed.items())
        with core.opened(sweep) as (table, pending):
            slurm.refuse_live(sweep.out)
            status = local.run(sweep, table, pending, workers)
            code = core.report(sweep, table)
    except UsageError as e:
        print(f"sweep: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT, []
    return (code if status is None else status), table.rows()


def write_rows(path, rows, fields):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


def draw(fig: Figure, sweep_dir: Path, table_rows, fig_dir: Path):
    """Draws one figure from the rows of its sweep's results table; returns the rows it plotted
    (also in NAME.csv)."""
    rows = [r for r in table_rows if r["status"] == "ok"]
    png, data = fig_dir / f"{fig.name}.png", fig_dir / f"{fig.name}.csv"
    if not rows:
        raise RuntimeError(f"{fig.name}: no finished point in {sweep_dir}")
    if fig.style == "contour":
        x, y = fig.axes
        figures.contour_figure(rows, x, y, png, fig.title)
        write_rows(data, rows, [x, y, "flow", "err"])
        return rows
    if fig.style == "gamma":
        series = {}
        for r in rows:
            series.setdefault(f"s = {r['s']}", []).append(r)
        figures.flow_vs_gamma_figure(series, png)
        write_rows(data, rows, ["s", "f", "flow", "err"])
        return rows
    if fig.style == "controls":
        for r in rows:
            r["label"] = r["base"] + (" mirrored" if r["mirror"] == "yes" else "")
        figures.controls_figure(rows, png, fig.title)
        write_rows(data, rows, ["label", "base", "mirror", "flow", "err"])
        return rows
    curves, plotted, panels = [], [], {}
    min_count = PROFILE_MIN_COUNT if fig.style == "profiles" else plots.SNAPSHOT_MIN_COUNT
    for r in rows:
        summary = Summary.load(sweep_dir / "points" / r["dir"])
        label = ", ".join(f"{k} = {r[k]}" for k in fig.grids["reduced"] if k != "f")
        curves.append((label, summary))
        panels.setdefault(f"f = {r['f']}" if "f" in r else "", []).append((label, summary))
        for lev in summary.levels(min_count=min_count):
            plotted.append(
                {
                    **{k: r[k] for k in fig.grids["reduced"]},
                    "z": lev.z,
                    "v": lev.v,
                    "err": lev.err,
                    "count": lev.count,
                }
            )
    if fig.style == "profiles":
        plots.profile_panels(sorted(panels.items()), png, title=fig.title, min_count=min_count)
    else:
        point = sweep_dir / "points" / rows[0]["dir"]
        plots.snapshot_plot(point / "snapshot.dump", curves[0][1], png)
    write_rows(data, plotted, list(fig.grids["reduced"]) + ["z", "v", "err", "count"])
    return plotted


def cost_per_grain_step(sweep_dir: Path, rows):
    """Measured wall seconds per grain-step of the finished points of a sweep (its table rows)."""
    costs = []
    for r in rows:
        if r["status"] != "ok" or not r["wall_time"]:
            continue
        summary = Summary.load(sweep_dir / "points" / r["dir"])
        costs.append(r["wall_time"] / summary.grain_steps)
    return costs


def full_cost_estimate(fig: Figure, per_grain_step):
    """Seconds of one core for the --full sweep of a figure."""
    grid = {k: parse_values(parameters.SPECS[k], v) for k, v in fig.grids["full"].items()}
    base = {**parameters.defaults(), **fig.fixed, **fig.protocol("full")}
    return sum(
        per_grain_step * cost.grain_steps({**base, **dict(zip(grid, combo))})
        for combo in itertools.product(*grid.values())
    )


def add_parser(sub):
    for name, helptext in (
        ("reproduce", "all the paper's figures (and beyond)"),
        ("figure", "one figure: fig1 ... fig6, no_rotation, controls, gamma"),
    ):
        p = sub.add_parser(
            name,
            help=helptext,
            description=__doc__,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        if name == "figure":
            p.add_argument("names", nargs="+", choices=sorted(FIGURES), metavar="NAME")
        p.add_argument("--full", action="store_true", help="the paper's protocol and grids")
        p.add_argument("--tiny", action="store_true", help=argparse.SUPPRESS)
        p.add_argument("--engine", default="launcher", type=engines.argument)
        p.add_argument("--workers", type=int, default=2)
        p.add_argument("--out", default="runs/reproduce")
        p.set_defaults(run=run)


def run(args):
    fidelity = "full" if args.full else ("tiny" if args.tiny else "reduced")
    names = getattr(args, "names", None) or list(FIGURES)
    engine = engines.get(args.engine)
    out = Path(args.out)
    out_fidelity = out / fidelity
    fig_dir = out_fidelity / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    status, report = 0, []
    start = time.time()
    for name in names:
        fig = FIGURES[name]
        sweep_dir = out_fidelity / "sweeps" / name
        print(f"== {name}: {fig.title}", flush=True)
        t0 = time.time()
        rc, rows = run_sweep(fig, fidelity, sweep_dir, engine, args.workers)
        if rc == EXIT_BAD_INPUT or rc > 128:  # bad input, or stopped by a signal
            return rc
        if rc != 0:
            status = 1
            print(f"{name}: some points failed (see {sweep_dir}/results.csv); drawing the rest")
        try:
            draw(fig, sweep_dir, rows, fig_dir)
        except RuntimeError as e:
            print(e, file=sys.stderr)
            status = 1
            continue
        costs = cost_per_grain_step(sweep_dir, rows)
        estimate = full_cost_estimate(fig, float(np.median(costs))) if costs else float("nan")
        report.append((name, time.time() - t0, len(rows), estimate))
    print(f"\nfigures in {fig_dir}; {time.time() - start:.0f} s in all")
    print(f"{'figure':12s} {'points':>6s} {'wall s':>8s} {'--full estimate (core-hours)':>30s}")
    for name, wall, n, estimate in report:
        print(f"{name:12s} {n:6d} {wall:8.0f} {estimate / 3600:30.1f}")
    return status
