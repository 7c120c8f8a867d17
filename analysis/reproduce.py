# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis reproduce | figure NAME: the paper's figures (and the ones beyond it) from
sweeps of the scene deck.

    python3 -m analysis reproduce [--full] [--engine launcher|plugin[:YEAR]|reference] [--workers 2]
    python3 -m analysis figure fig2 [--full] ...

Each figure is one resumable sweep into OUT/FIDELITY/sweeps/NAME (OUT relative to the current
directory), run in this process by the sweep command's core and local backend (analysis/sweep/),
then a picture OUT/FIDELITY/figures/NAME.png drawn from the plotted numbers beside it (NAME.csv,
units in its header; --redraw DIR draws the pictures again from the CSVs in DIR, running
nothing). The default fidelity is reduced (short runs, coarse grids); --full uses the paper's
protocol (1000 cycles, 100 discarded, 10 blocks) and finer grids. The wall times measured for
each are in docs/timings.md; a run prints the estimated core-hours of --full from steady-state
rates (analysis/cost.py). A point that stops with [step_limit] runs again at half its dt (up to
twice; --no-retry-step-limit turns this off), which results.csv and NAME.csv record (columns
dt_used, retry) and the picture marks. Rerunning resumes.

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
import itertools
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from analysis import cost, engines, figures, model, parameters, paths, plots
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
            "Fig. 1: part of a system with s = 40, stratified flow",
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
            "Overall flow against Γ (h = 4)",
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


def run_sweep(fig: Figure, fidelity, out: Path, engine: engines.Engine, workers, retry=True):
    """Runs (or resumes) the figure's sweep into out on this machine, as the sweep command does
    (retry: a point that stops with [step_limit] runs again at a smaller dt): its exit status,
    the rows of its results table (store.result_row: the parameters as canonical strings, the
    numbers as numbers) and the steady-state rate measured on its points (None if none ran long
    enough)."""
    fixed = {**fig.fixed, **fig.protocol(fidelity)}
    try:
        sweep = core.build_sweep(out, engine, fig.grids[fidelity].items(), fixed.items())
        with core.opened(sweep, retry_step_limit=retry) as (table, pending):
            slurm.refuse_live(sweep.out)
            status = local.run(sweep, table, pending, workers, retry_step_limit=retry)
            code = core.report(sweep, table)
            rate = sweep.measured_rate(table.records)
    except UsageError as e:
        print(f"sweep: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT, [], None
    return (code if status is None else status), table.rows(), rate


# the columns of every point row of a figure's CSV after its own: how the point ran
POINT_COLUMNS = ["blocks", "dt_used", "status", "retry", "flag"]


def point_fields(r) -> dict:
    """How a point of the results table ran, as the figure's CSV gives it: its blocks, the step
    it took, its status, why it ran at a smaller dt, and its flag (a column of the results table
    where one marks doubtful points, '' otherwise)."""
    return {
        "blocks": r.get("blocks_done"),
        "dt_used": r.get("dt_used"),
        "status": r["status"],
        "retry": r.get("retry") or "",
        "flag": r.get("flag") or "",
    }


def figure_values(fig: Figure, **grid_values) -> dict:
    """Every deck variable of one of the figure's points: the deck's defaults, the figure's
    fixed values and the given grid values."""
    return {**parameters.defaults(), **fig.fixed, **grid_values}


def plotted_rows(fig: Figure, sweep_dir: Path, table_rows):
    """The rows a figure plots from its sweep's results table (and, for profiles and the
    snapshot, its points' summaries), and its columns, as its CSV holds them; the snapshot's
    grains too (None for the other styles)."""
    keys = list(fig.grids["reduced"])
    if fig.style in ("contour", "gamma", "controls"):
        rows = []
        for r in table_rows:
            row = {k: r[k] for k in keys + ["flow", "err"]}
            row.update(point_fields(r))
            rows.append(row)
        if fig.style == "contour":
            for row in rows:
                row.update({k: float(row[k]) for k in fig.axes})
            return rows, list(fig.axes) + ["flow", "err"] + POINT_COLUMNS, None
        if fig.style == "gamma":
            defaults = figure_values(fig)
            for row in rows:
                row["s"], row["f"] = float(row["s"]), float(row["f"])
                row["Gamma"] = figures.gamma(row["f"], float(defaults["g"]), float(defaults["A"]))
            return rows, ["s", "f", "Gamma", "flow", "err"] + POINT_COLUMNS, None
        for row in rows:
            row["label"] = row["base"] + (" mirrored" if row["mirror"] == "yes" else "")
        return rows, ["label", "base", "mirror", "flow", "err"] + POINT_COLUMNS, None
    min_count = PROFILE_MIN_COUNT if fig.style == "profiles" else plots.SNAPSHOT_MIN_COUNT
    rows, grains = [], None
    for r in table_rows:
        where = {k: float(r[k]) for k in keys}
        run = point_fields(r)
        if r["status"] != "ok":
            rows.append({**where, **run})
            continue
        pdir = sweep_dir / "points" / r["dir"]
        summary = Summary.load(pdir)
        levels = plots.level_rows(summary, min_count, **where)
        rows += [{**level, **run} for level in levels]
        if fig.style == "snapshot" and grains is None:
            grains, step = plots.snapshot_grains(pdir / "snapshot.dump")
            phase = model.base_phase(step, int(summary.data["steps_per_cycle"]))
            grains = [
                {"x": x, "y": y, "radius": rad, "base_phase": phase}
                for x, y, rad in zip(grains["x"], grains["y"], grains["radius"])
            ]
    return rows, keys + plots.LEVEL_COLUMNS + POINT_COLUMNS[1:], grains  # blocks: a level's


GRAIN_COLUMNS = ["x", "y", "radius", "base_phase"]


def csv_paths(fig: Figure, directory: Path):
    """The figure's CSV in a directory, and its second one (the snapshot's grains) or None."""
    grains = directory / f"{fig.name}_grains.csv" if fig.style == "snapshot" else None
    return directory / f"{fig.name}.csv", grains


def draw(fig: Figure, sweep_dir: Path, table_rows, fig_dir: Path):
    """Writes the figure's CSV from the rows of its sweep's results table (and its points'
    summaries), then draws NAME.png from that CSV (redraw); returns the rows it plotted."""
    if fig.style == "snapshot" and not any(r["status"] == "ok" for r in table_rows):
        raise RuntimeError(f"{fig.name}: no finished point in {sweep_dir}")
    rows, columns, grains = plotted_rows(fig, sweep_dir, table_rows)
    table, grain_table = csv_paths(fig, fig_dir)
    figures.write_table(table, rows, columns)
    if grain_table is not None:
        figures.write_table(grain_table, grains, GRAIN_COLUMNS)
    redraw(fig, fig_dir)
    return rows


def picture(fig: Figure, rows, grains=None):
    """The matplotlib figure of a Figure from its plotted rows (and the snapshot's grains)."""
    if fig.style == "contour":
        x, y = fig.axes
        return figures.contour_figure(rows, x, y, fig.title)
    if fig.style == "gamma":
        return figures.flow_vs_gamma_figure(rows, fig.title)
    if fig.style == "controls":
        return figures.controls_figure(rows, fig.title)
    if fig.style == "profiles":
        return figures.profiles_figure(rows, fig.title)
    ok = [r for r in rows if r.get("status", "ok") == "ok" and r.get("z") is not None]
    values = figure_values(fig, **({k: ok[0][k] for k in fig.grids["reduced"]} if ok else {}))
    values = {k: (f"{v:.12g}" if isinstance(v, float) else v) for k, v in values.items()}
    phase = grains[0]["base_phase"] if grains else 0.0
    arrays = {k: np.array([g[k] for g in grains or []]) for k in ("x", "y", "radius")}
    return figures.snapshot_figure(
        ok,
        arrays,
        plots.base_at(values, phase),
        float(values["base_d"]),
        f"{fig.title}\n{plots.snapshot_title(values, phase)}",
    )


def redraw(fig: Figure, directory: Path) -> Path:
    """Draws directory/NAME.png from directory/NAME.csv (and NAME_grains.csv for the snapshot),
    running nothing; FileNotFoundError naming a missing CSV."""
    table, grain_table = csv_paths(fig, Path(directory))
    for path in (table, grain_table):
        if path is not None and not path.exists():
            raise FileNotFoundError(f"{fig.name}: {path} is missing: nothing to draw it from")
    rows = figures.read_table(table)
    grains = figures.read_table(grain_table) if grain_table else None
    return figures.save(picture(fig, rows, grains), Path(directory) / f"{fig.name}.png")


def full_cost_estimate(fig: Figure, engine: engines.Engine, rate=None):
    """Seconds of one core for the --full sweep of a figure: the cost model's estimate of every
    point at a steady-state rate (a measured one where given, else the engine's in cost.py)."""
    grid = {k: parse_values(parameters.SPECS[k], v) for k, v in fig.grids["full"].items()}
    base = {**parameters.defaults(), **fig.fixed, **fig.protocol("full")}
    return sum(
        cost.seconds({**base, **dict(zip(grid, combo))}, engine, rate=rate)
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
        p.add_argument(
            "--out",
            default="runs/reproduce",
            type=paths.caller_path,
            help="output directory, relative to the current one (default runs/reproduce)",
        )
        p.add_argument(
            "--no-retry-step-limit",
            dest="retry",
            action="store_false",
            help="record a point that stops with [step_limit] as failed instead of running it "
            "again at a smaller dt",
        )
        p.add_argument(
            "--redraw",
            type=paths.caller_path,
            metavar="DIR",
            help="draw the pictures again from the CSVs in DIR (NAME.csv), running nothing",
        )
        p.set_defaults(run=run)


def run_redraw(names, directory: Path) -> int:
    status = 0
    for name in names:
        try:
            print(f"drew {redraw(FIGURES[name], directory)}")
        except (FileNotFoundError, KeyError, ValueError) as e:
            print(f"{name}: cannot redraw: {e}", file=sys.stderr)
            status = 1
    return status


def run(args):
    fidelity = "full" if args.full else ("tiny" if args.tiny else "reduced")
    names = getattr(args, "names", None) or list(FIGURES)
    if args.redraw:
        if not args.redraw.is_dir():
            print(f"--redraw {args.redraw}: no such directory", file=sys.stderr)
            return EXIT_BAD_INPUT
        return run_redraw(names, args.redraw)
    engine = engines.get(args.engine)
    out_fidelity = args.out / fidelity
    fig_dir = out_fidelity / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    status, report, measured = 0, [], False
    start = time.time()
    for name in names:
        fig = FIGURES[name]
        sweep_dir = out_fidelity / "sweeps" / name
        print(f"== {name}: {fig.title}", flush=True)
        t0 = time.time()
        rc, rows, rate = run_sweep(fig, fidelity, sweep_dir, engine, args.workers, args.retry)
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
        measured = measured or rate is not None
        estimate = full_cost_estimate(fig, engine, rate)
        report.append((name, time.time() - t0, len(rows), estimate))
    print(f"\nfigures in {fig_dir}; {time.time() - start:.0f} s in all")
    print(f"{'figure':12s} {'points':>6s} {'wall s':>8s} {'--full estimate (core-hours)':>30s}")
    for name, wall, n, estimate in report:
        print(f"{name:12s} {n:6d} {wall:8.0f} {estimate / 3600:30.1f}")
    print(
        "(--full estimates at "
        + (
            "the steady-state rates measured on the points that ran long enough, "
            "else the engine's in analysis/cost.py)"
            if measured
            else f"the {engine.family} engine's steady-state rate in analysis/cost.py: no point "
            "here ran long enough to time one)"
        )
    )
    return status
