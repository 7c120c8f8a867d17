# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis error_vs_runtime: the honest error of a point's overall flow against the
run time it costs, in cycles and in CPU seconds, for each engine and time step.

For each engine, point and dt, R replicas (different seeds) run `--cycles` cycles each; their
per-cycle series give, for every shorter length, the error that length would have had (the
engines guarantee it: a run stopped at cycle C is, up to C, the run of any length). Two curves per
point against the cycles of all replicas together and the CPU seconds they took (the processes'
own CPU time, which other work on the machine does not inflate as it does wall time):
the replicas combined (analysis/precision.py, the point's honest error) and one run alone (its
own reblocked error, which no replica checks: a lower bound where the layer's memory is long).
A star marks where the target rule stops at --target (half the contour interval by default),
replayed on the same series. Output: error_vs_runtime.csv (units in its header) and .png in
--out; --redraw draws the .png again from the CSV there, running nothing. An engine that writes
no per-cycle series yet is reported and left out."""

import math
import resource
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from analysis import engines, figures, parameters, paths, precision, replicas  # noqa: E402
from analysis.precision import CONTOUR_INTERVAL, REFERENCE_ERROR  # noqa: E402

DEFAULTS = parameters.defaults()
# the points of the plot: the demo's, and the point of Fig. 2 whose cycles_needed for half the
# contour interval is the largest in `reproduce --full --target-error 0.0065` (4 replicas per
# point; docs/reproduction.md, Error against run time)
POINTS = {
    "demo": dict(h=4, s=parameters.DEMO_TEETH, f=0.5),
    "hardest": dict(h=4, s=25, f=0.7),
}
LENGTHS = 24  # lengths per curve, spaced geometrically


def add_parser(sub):
    p = sub.add_parser(
        "error_vs_runtime", help="the honest error of a point against its run time, per engine"
    )
    p.add_argument(
        "--points",
        nargs="+",
        default=list(POINTS),
        choices=sorted(POINTS),
        help="the points to run (demo: h = 4, s = 10, f = 0.5; hardest: Fig. 2's)",
    )
    p.add_argument(
        "--engines",
        nargs="+",
        default=["launcher", "reference"],
        type=engines.argument,
    )
    p.add_argument("--dts", type=float, nargs="+", default=[DEFAULTS["dt"]])
    p.add_argument("--replicas", type=int, default=precision.REPLICAS)
    p.add_argument("--cycles", type=int, default=2000, help="cycles per replica")
    p.add_argument("--equilibrate", type=int, default=DEFAULTS["equilibrate"])
    p.add_argument("--target", type=float, default=REFERENCE_ERROR)
    p.add_argument("--workers", type=int, default=2, help="replicas run side by side")
    p.add_argument(
        "--out",
        default="runs/error_vs_runtime",
        type=paths.caller_path,
        help="output directory (runs/error_vs_runtime)",
    )
    p.add_argument(
        "--redraw",
        action="store_true",
        help="draw error_vs_runtime.png again from the error_vs_runtime.csv in --out",
    )
    p.set_defaults(run=run)


FIELDS = [
    "engine",
    "point",
    "h",
    "s",
    "f",
    "dt",
    "estimate",
    "replicas",
    "cycles",
    "cpu_time",
    "flow",
    "err",
    "converged",
    "status",
    "message",
]


def check(args) -> str:
    """What is wrong with the arguments ('' when nothing)."""
    if args.replicas < 2:
        return f"--replicas {args.replicas}: at least 2 (one run alone is the other curve)"
    if any(not dt > 0 for dt in args.dts):
        return "--dts must be positive"
    if not (math.isfinite(args.target) and args.target > 0):
        return f"--target {args.target}: a positive error (sigma/tau)"
    if args.workers < 1:
        return "--workers must be at least 1"
    least = args.equilibrate + precision.MIN_MEASURED
    if args.cycles < least or (args.cycles - args.equilibrate) % precision.BLOCK_CYCLES:
        return (
            f"--cycles {args.cycles}: at least --equilibrate + {precision.MIN_MEASURED} = {least}, "
            f"and --equilibrate plus a multiple of {precision.BLOCK_CYCLES}"
        )
    return ""


def run(args):
    why = check(args)
    if why:
        print(f"error_vs_runtime: {why}", file=sys.stderr)
        return 2
    out = args.out
    if args.redraw:
        table = out / "error_vs_runtime.csv"
        if not table.exists():
            print(f"error_vs_runtime: {table} is missing: nothing to redraw", file=sys.stderr)
            return 2
        rows = figures.read_table(table)
        figures.save(plot(rows, args.target), out / "error_vs_runtime.png")
        print(f"drew {out / 'error_vs_runtime.png'}")
        return 0
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for engine in [engines.get(name) for name in args.engines]:
        for name in args.points:
            for dt in args.dts:
                scene = dict(POINTS[name], dt=dt)
                print(f"{engine.name}, {name} {scene}: {args.replicas} x {args.cycles} cycles ...")
                rows += point_rows(engine, name, scene, args, out / engine.name / f"{name}_dt{dt}")
    figures.write_table(out / "error_vs_runtime.csv", rows, FIELDS)
    figures.save(plot(rows, args.target), out / "error_vs_runtime.png")
    print_table(rows)
    print(f"\nwrote {out / 'error_vs_runtime.csv'} and {out / 'error_vs_runtime.png'}")
    return 0


def cpu_seconds() -> float:
    """The CPU time (user and system) of this process's ended child processes so far."""
    used = resource.getrusage(resource.RUSAGE_CHILDREN)
    return used.ru_utime + used.ru_stime


def run_point(engine, scene, args, pdir):
    """The replicas of one point, side by side: their summaries and the CPU seconds per cycle
    they took (each replica is one engine process of this process, and all have the same
    physics), or None and the reason if one failed."""
    params = dict(
        scene,
        cycles=args.cycles,
        equilibrate=args.equilibrate,
        blocks=(args.cycles - args.equilibrate) // precision.BLOCK_CYCLES,
        strata="no",
        **parameters.no_restarts(engine),
    )
    pdir.mkdir(parents=True, exist_ok=True)
    for k in range(args.replicas):
        replicas.release(pdir, k)
    plan = replicas.Plan(replicas=args.replicas)
    point = replicas.PointRun(engine, params, pdir, plan, slots=args.workers)
    before = cpu_seconds()
    point.start()
    while not point.poll():
        time.sleep(0.2)
    try:
        point.result()
    except replicas.Failed as e:
        return None, f"replica in {e.rdir}: {e.reason}: {e.ending.message if e.ending else ''}"
    except ValueError as e:
        return None, str(e)
    found = replicas.claims(pdir)
    summaries = [replicas.Summary.load(replicas.replica_dir(pdir, k)) for k in found]
    per_cycle = (cpu_seconds() - before) / sum(replicas.cycles_run(s) for s in summaries)
    return (summaries, per_cycle), ""


def point_rows(engine, name, scene, args, pdir) -> list:
    """The rows of one point: for lengths from the shortest the estimate takes to the whole
    runs, the replicas combined and one run alone, and where the target rule stops."""
    base = dict(engine=engine.name, point=name, **scene)
    done, failure = run_point(engine, scene, args, pdir)
    if done is None:
        return [dict(base, status="failed", message=failure)]
    summaries, per_cycle = done
    series = [replicas.series_of(s) for s in summaries]
    floor = args.equilibrate
    rows = []
    lengths = np.unique(
        np.geomspace(floor + precision.MIN_MEASURED, args.cycles, LENGTHS).round().astype(int)
    )
    for n in lengths:
        one = precision.run_estimate(series[0].head(n), floor)
        both = precision.combine(precision.run_estimate(x.head(n), floor) for x in series)
        for label, est, r in (("one run", one.overall, 1), ("replicas", both.overall, len(series))):
            rows.append(
                dict(
                    base,
                    estimate=label,
                    replicas=r,
                    cycles=int(n) * r,
                    cpu_time=float(n) * r * per_cycle,
                    flow=est.mean if label == "one run" else est.value,
                    err=est.error,
                    converged=str(est.converged),
                    status="ok",
                    message=est.reason,
                )
            )
    target = precision.Target(args.target, max_cycles=args.cycles, replicas=len(series))
    stop = precision.replay(series, target, floor)
    c = stop.point.overall
    rows.append(
        dict(
            base,
            estimate="target rule",
            replicas=stop.point.replicas,
            cycles=sum(stop.lengths),
            cpu_time=sum(stop.lengths) * per_cycle,
            flow=c.value,
            err=c.error,
            converged=str(c.converged),
            status="ok",
            message=f"stopped by {stop.stopped_by} at {args.target:g}",
        )
    )
    return rows


def print_table(rows):
    print(
        f"\n{'engine':9s} {'point':8s} {'estimate':12s} {'cycles':>7s} {'CPU s':>8s} "
        f"{'flow':>9s} {'err':>8s} converged"
    )
    for r in rows:
        if r["status"] != "ok":
            print(f"{r['engine']:9s} {r['point']:8s} failed: {r['message']}")
            continue
        print(
            f"{r['engine']:9s} {r['point']:8s} {r['estimate']:12s} {r['cycles']:7d} "
            f"{r['cpu_time']:8.1f} {r['flow']:+9.5f} {r['err']:8.5f} {r['converged']}"
        )


def plot(rows, target=REFERENCE_ERROR):
    """The honest error against the cycles (left) and the CPU seconds (right) of all replicas
    together, per engine, point and dt: the replicas combined (solid) and one run
    alone (dashed, open markers: no replica checks it); a star where the target rule stopped;
    the contour interval and the target as horizontal lines."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8), sharey=True, layout="constrained")
    markers = {"launcher": "o", "plugin": "s", "reference": "^"}
    ok = [r for r in rows if r["status"] == "ok"]
    keys = sorted({(r["engine"], r["point"], r["dt"]) for r in ok})
    for k, (engine, point, dt) in enumerate(keys):
        mine = [r for r in ok if (r["engine"], r["point"], r["dt"]) == (engine, point, dt)]
        colour = f"C{k}"
        label = (
            f"{engine}, {point} (h = {mine[0]['h']:g}, s = {mine[0]['s']:g}, f = {mine[0]['f']:g})"
        )
        if len({r["dt"] for r in ok}) > 1:
            label += f", dt = {dt:g} τ"
        for ax, x in zip(axes, ("cycles", "cpu_time")):
            for estimate, style in (("replicas", "-"), ("one run", "--")):
                curve = sorted((r for r in mine if r["estimate"] == estimate), key=lambda r: r[x])
                if not curve:
                    continue
                n = int(curve[0]["replicas"])
                ax.loglog(
                    [r[x] for r in curve],
                    [r["err"] for r in curve],
                    ls=style,
                    marker=markers.get(engine.split(":")[0], "o"),
                    ms=3,
                    mfc=colour if estimate == "replicas" else "none",
                    color=colour,
                    label=f"{label}: {n} replicas"
                    if estimate == "replicas"
                    else f"{label}: one run",
                )
            for r in mine:
                if r["estimate"] == "target rule":
                    ax.loglog(r[x], r["err"], marker="*", ms=12, color=colour, mec="k", ls="none")
    for ax in axes:
        for level, text in ((CONTOUR_INTERVAL, "contour interval"), (target, "target")):
            ax.axhline(level, color="k", lw=0.8, ls=":" if text == "target" else "--")
            ax.text(
                0.01,
                level * 1.06,
                f"{text}, {level:g} σ/τ",
                fontsize=7,
                transform=ax.get_yaxis_transform(),
            )
    axes[0].set_xlabel("run length, all replicas together (cycles)")
    axes[1].set_xlabel("CPU time, all replicas together (s)")
    axes[0].set_ylabel("error of the overall flow (σ/τ)")
    fig.suptitle(
        "honest error against run time\nsolid: the replicas combined (their scatter checks "
        "their errors); dashed, open markers: one run alone\n(no replica checks it: a lower "
        "bound where the memory is long); star: where the target rule stops",
        fontsize=8,
    )
    # beside the panels: inside, it would hide the slowest curves' ends
    axes[1].legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return fig
