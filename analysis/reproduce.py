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

Beyond the 2D model, run by `figure NAME` only (docs/cell.md: the quasi-2D cell of spheres):

    cell_row       Fig. 2's row f = 0.5 in a cell of gap 1.05 with frictionless walls, and in 2D
    cell_gap       the flow at s = 10 and 30 (h = 4) against the gap, walls with and without
                   friction, a cell periodic in depth and the 2D layer
    cell_profiles  v(z) at h = 8, s = 40 against the gap and the wall friction
"""

import argparse
import itertools
import re
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from analysis import cell_figures, cost, engines, figures, model, parameters, paths, plots
from analysis.results import Summary
from analysis.sweep import cli, core, local, slurm, store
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


@dataclass(frozen=True)
class Part:
    """One of the sweeps a figure draws together: its label in the figure (and the name of its
    sweep's directory), its grids per fidelity and the values it fixes over the figure's."""

    label: str
    grids: dict  # fidelity -> {variable: spec}
    fixed: dict = field(default_factory=dict)

    @property
    def directory(self) -> str:
        """Its sweep's directory name: the label in lower case, words joined by '_'."""
        return re.sub(r"[^a-z0-9.]+", "_", self.label.lower()).strip("_")


@dataclass
class Figure:
    name: str
    title: str
    grids: dict  # fidelity -> {variable: spec}; {} for a figure of parts
    fixed: dict  # common values
    style: str  # contour | profiles | snapshot | controls | gamma | flow_curves | gap | gap_profiles
    axes: tuple = ()
    profile: bool = False  # needs per-level bookkeeping and the longer protocol
    extra: dict = field(default_factory=dict)
    parts: tuple = ()  # Part, ...: several sweeps drawn together (their rows say which: part)
    paper: bool = True  # reproduce runs it (the others: figure NAME)

    def protocol(self, fidelity):
        return (PROFILE_PROTOCOLS if self.profile else PROTOCOLS)[fidelity]

    def sweeps(self):
        """(part, grids, fixed) of each sweep the figure draws: its parts, or its own grid (part
        None)."""
        if not self.parts:
            return [("", self.grids, self.fixed)]
        return [(p, p.grids, {**self.fixed, **p.fixed}) for p in self.parts]

    def keys(self) -> list:
        """The grid variables of its sweeps, each once, in order."""
        return list(dict.fromkeys(k for _, g, _ in self.sweeps() for k in g["reduced"]))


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

# The quasi-2D cell (docs/cell.md): the reversals of the paper against the gap D and the walls'
# friction, a cell periodic in depth (period 4) and the 2D layer beside them
CELL_FRICTIONLESS = dict(dimension=3, cell="walls", gap=1.05, mu_w=0, gamma_s_w=0)
CELL_ROW_S = {
    "tiny": {"s": "10"},
    "reduced": {"s": "5,10,20,30,40"},
    "full": {"s": "5:45:5"},
}
CELL_REVERSAL_S = {"tiny": {"s": "10"}, "reduced": {"s": "10,30"}, "full": {"s": "10,30"}}
CELL_GAPS = {
    "tiny": {"s": "10", "gap": "1.05,2", "mu_w": "0"},
    "reduced": {"s": "10,30", "gap": "1.05,2,4", "mu_w": "0,0.5"},
    "full": {"s": "10,30", "gap": "1.05,1.5,2,4", "mu_w": "0,0.5"},
}
CELL_PERIODIC_S = {k: {**g, "gap": "4"} for k, g in CELL_REVERSAL_S.items()}
CELL_ONE = {k: {"s": "40"} for k in PROTOCOLS}
CELL_PERIODIC_ONE = {k: {"s": "40", "gap": "4"} for k in PROTOCOLS}
CELL_PROFILE_GAPS = {
    k: {"s": "40", **{n: v for n, v in g.items() if n != "s"}} for k, g in CELL_GAPS.items()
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
        Figure(
            "cell_row",
            "Fig. 2's row f = 0.5 (h = 4) in a cell of gap 1.05 with frictionless walls",
            {},
            dict(h=4, f=0.5, strata="no"),
            "flow_curves",
            axes=("s",),
            parts=(
                Part("2D layer", CELL_ROW_S),
                Part("cell, gap 1.05, frictionless walls", CELL_ROW_S, CELL_FRICTIONLESS),
            ),
            paper=False,
        ),
        Figure(
            "cell_gap",
            "The reversal at h = 4, f = 0.5 against the cell's gap and wall friction",
            {},
            dict(h=4, f=0.5, strata="no"),
            "gap",
            parts=(
                Part("walls", CELL_GAPS, dict(dimension=3, cell="walls")),
                Part("periodic in depth", CELL_PERIODIC_S, dict(dimension=3, cell="periodic")),
                Part("2D layer", CELL_REVERSAL_S),
            ),
            paper=False,
        ),
        Figure(
            "cell_profiles",
            "The counterflow at h = 8, f = 0.5, s = 40 against the cell's gap and wall friction",
            {},
            dict(h=8, f=0.5),
            "gap_profiles",
            profile=True,
            parts=(
                Part("walls", CELL_PROFILE_GAPS, dict(dimension=3, cell="walls")),
                Part("periodic in depth", CELL_PERIODIC_ONE, dict(dimension=3, cell="periodic")),
                Part("2D layer", CELL_ONE),
            ),
            paper=False,
        ),
    ]
}
# what reproduce runs: the paper's figures and the ones beyond it in the 2D model
PAPER = [name for name, fig in FIGURES.items() if fig.paper]


def run_sweep(
    fig: Figure, fidelity, out: Path, engine: engines.Engine, workers, retry=True, plan=None
):
    """Runs (or resumes) the figure's sweeps into out (a figure of parts: out/DIRECTORY each) on
    this machine, as the sweep command does (retry: a point that stops with [step_limit] runs
    again at a smaller dt; plan: its replicas and target, replicas.Plan): its exit status, the
    rows of its results tables (store.result_row: the parameters as canonical strings, the
    numbers as numbers; with part, the label of their part, and sweep_dir) and the steady-state
    rate measured on its points (None if none ran long enough)."""
    status, rows, rates = 0, [], []
    for part, grids, fixed in fig.sweeps():
        where = out / part.directory if part else out
        rc, part_rows, rate = _run_one(
            where,
            engine,
            grids[fidelity],
            {**fixed, **fig.protocol(fidelity)},
            workers,
            retry,
            plan,
        )
        if rc == EXIT_BAD_INPUT or rc > 128:
            return rc, [], None
        status = status or rc
        label = part.label if part else ""
        rows += [{**r, "part": label, "sweep_dir": where} for r in part_rows]
        rates += [rate] if rate is not None else []
    return status, rows, (min(rates) if rates else None)


def _run_one(out, engine, grid, fixed, workers, retry, plan):
    """One sweep of a figure: its exit status, its results table's rows and its measured rate."""
    try:
        sweep = core.build_sweep(out, engine, grid.items(), fixed.items(), plan=plan)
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
POINT_COLUMNS += ["error_from", "replicas", "cycles_used"]


def point_fields(r) -> dict:
    """How a point of the results table ran, as the figure's CSV gives it: its blocks, the step
    it took, its status, why it ran at a smaller dt, its flag (what is doubtful about its error,
    '' when nothing is), where its error comes from (replicas, or one run no replica has
    checked), its replicas and the cycles they ran."""
    return {
        "blocks": r.get("blocks_done"),
        "dt_used": r.get("dt_used"),
        "status": r["status"],
        "retry": r.get("retry") or "",
        "flag": r.get("flag") or "",
        "error_from": r.get("error_from") or "",
        "replicas": r.get("replicas"),
        "cycles_used": r.get("cycles_used"),
    }


def figure_values(fig: Figure, **grid_values) -> dict:
    """Every deck variable of one of the figure's points: the deck's defaults, the figure's
    fixed values and the given grid values."""
    return {**parameters.defaults(), **fig.fixed, **grid_values}


def plotted_rows(fig: Figure, sweep_dir: Path, table_rows):
    """The rows a figure plots from its sweeps' results tables (and, for profiles and the
    snapshot, its points' records and the snapshot's summary), and its columns, as its CSV holds
    them (a figure of parts: each row's part first); the snapshot's grains too (None for the
    other styles)."""
    keys = fig.keys()
    part = ["part"] if fig.parts else []
    if fig.style in ("contour", "gamma", "controls", "flow_curves", "gap"):
        rows = []
        for r in table_rows:
            row = {k: r.get(k) for k in part + keys + ["flow", "err"]}
            row.update(point_fields(r))
            rows.append(row)
        if fig.style in ("contour", "flow_curves", "gap"):
            numeric = fig.axes if fig.style == "contour" else keys
            for row in rows:
                row.update({k: float(row[k]) for k in numeric if row.get(k) not in (None, "")})
            shown = list(fig.axes) if fig.style == "contour" else part + keys
            return rows, shown + ["flow", "err"] + POINT_COLUMNS, None
        if fig.style == "gamma":
            defaults = figure_values(fig)
            for row in rows:
                row["s"], row["f"] = float(row["s"]), float(row["f"])
                row["Gamma"] = figures.gamma(row["f"], float(defaults["g"]), float(defaults["A"]))
            return rows, ["s", "f", "Gamma", "flow", "err"] + POINT_COLUMNS, None
        for row in rows:
            row["label"] = row["base"] + (" mirrored" if row["mirror"] == "yes" else "")
        return rows, ["label", "base", "mirror", "flow", "err"] + POINT_COLUMNS, None
    min_count = plots.SNAPSHOT_MIN_COUNT if fig.style == "snapshot" else PROFILE_MIN_COUNT
    rows, grains = [], None
    for r in table_rows:
        where = {k: float(r[k]) for k in keys if r.get(k) not in (None, "")}
        where.update({k: r[k] for k in part})
        run = point_fields(r)
        if r["status"] != "ok":
            rows.append({**where, **run})
            continue
        pdir = Path(r.get("sweep_dir", sweep_dir)) / "points" / r["dir"]
        levels = plots.level_rows(store.read_json(pdir / "done.json"), min_count, **where)
        rows += [{**run, **level} for level in levels]
        if fig.style == "snapshot" and grains is None:
            summary = Summary.load(pdir)
            grains, step = plots.snapshot_grains(pdir / "snapshot.dump")
            phase = model.base_phase(step, int(summary.data["steps_per_cycle"]))
            grains = [
                {"x": x, "y": y, "radius": rad, "base_phase": phase}
                for x, y, rad in zip(grains["x"], grains["y"], grains["radius"])
            ]
    columns = part + keys + plots.LEVEL_COLUMNS + POINT_COLUMNS[1:]  # blocks: a level's
    return rows, columns, grains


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
    if fig.style == "flow_curves":
        return cell_figures.curves_figure(rows, fig.axes[0], fig.title)
    if fig.style == "gap":
        return cell_figures.gap_figure(rows, fig.title)
    if fig.style == "gap_profiles":
        return cell_figures.gap_profiles_figure(rows, fig.title)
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
    """Seconds of one core for the --full sweeps of a figure: the cost model's estimate of every
    point at a steady-state rate (a measured one where given, else the engine's in cost.py)."""
    seconds = 0.0
    for _, grids, fixed in fig.sweeps():
        grid = {k: parse_values(parameters.SPECS[k], v) for k, v in grids["full"].items()}
        base = {**parameters.defaults(), **fixed, **fig.protocol("full")}
        seconds += sum(
            cost.seconds({**base, **dict(zip(grid, combo))}, engine, rate=rate)
            for combo in itertools.product(*grid.values())
        )
    return seconds


def add_parser(sub):
    for name, helptext in (
        ("reproduce", "all the paper's figures (and beyond)"),
        ("figure", "one figure: fig1 ... fig6, no_rotation, controls, gamma, cell_..."),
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
        cli.add_precision_options(p)
        p.set_defaults(run=run)


def run_label(plan) -> str:
    """What a fidelity's directory name adds for a plan: nothing for one run per point, else its
    target error or its replicas (a run of another plan is another sweep)."""
    if plan.plain:
        return ""
    if plan.target is not None:
        return f"_target{plan.target.error:g}"
    return f"_replicas{plan.replicas}"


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
    names = getattr(args, "names", None) or PAPER
    if args.redraw:
        if not args.redraw.is_dir():
            print(f"--redraw {args.redraw}: no such directory", file=sys.stderr)
            return EXIT_BAD_INPUT
        return run_redraw(names, args.redraw)
    engine = engines.get(args.engine)
    try:
        plan = cli.precision_plan(args)
    except UsageError as e:
        print(f"reproduce: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    out_fidelity = args.out / (fidelity + run_label(plan))
    fig_dir = out_fidelity / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    status, report, measured = 0, [], False
    start = time.time()
    for name in names:
        fig = FIGURES[name]
        sweep_dir = out_fidelity / "sweeps" / name
        print(f"== {name}: {fig.title}", flush=True)
        t0 = time.time()
        rc, rows, rate = run_sweep(fig, fidelity, sweep_dir, engine, args.workers, args.retry, plan)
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
