# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis error_vs_runtime: how the measured flow converges with time step and run
length, against wall time, for each engine.

For each engine and dt one run of equilibrate + max(lengths) cycles is made with 5-cycle blocks.
A run of L measured cycles is its first L cycles (the same seed gives exactly that run): its flow
is the mean of the first L/5 block values, its error the standard error of 10 equal groups of
them (docs/model.md's 10 blocks), and its wall time the measured one scaled by (equilibrate + L) /
(equilibrate + max L). The 'difference' is |flow - flow(finest dt, longest run)|, whose own error
is the combination of both block errors; the reference run itself (difference 0) has no point
on the logarithmic axis. Output: error_vs_runtime.csv (units in its header) and .png in --out;
--redraw draws the .png again from the CSV there, running nothing."""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from analysis import engines, figures, parameters, paths  # noqa: E402
from analysis.figures import CONTOUR_INTERVAL  # noqa: E402

DEFAULTS = parameters.defaults()

SMALL_BLOCK = 5  # cycles
GROUPS = 10  # blocks of the error estimate


def prefix_stats(block_values, length):
    """Flow and block error of the first `length` measured cycles (5-cycle block values)."""
    n = length // SMALL_BLOCK
    if n < GROUPS or n % GROUPS:
        raise ValueError(f"length {length} must be a multiple of {SMALL_BLOCK * GROUPS} cycles")
    groups = np.asarray(block_values[:n]).reshape(GROUPS, -1).mean(axis=1)
    return groups.mean(), groups.std(ddof=1) / np.sqrt(GROUPS)


def run_one(engine: engines.Engine, scene, dt, cycles, equilibrate, out):
    params = dict(
        scene,
        dt=dt,
        cycles=equilibrate + cycles,
        equilibrate=equilibrate,
        blocks=cycles // SMALL_BLOCK,
        strata="no",
    )
    res = engine.run_scene({**params, **parameters.no_restarts(engine)}, out)
    summary = res.summary()
    if res.returncode != 0 or summary is None:
        tail = " | ".join(l for l in res.output.splitlines()[-3:] if l.strip())
        return None, res.wall_time, tail
    return summary.block_values, res.wall_time, ""


def add_parser(sub):
    p = sub.add_parser("error_vs_runtime", help="flow error against run time, per dt and engine")
    p.add_argument("--f", type=float, default=DEFAULTS["f"])
    p.add_argument("--s", type=int, default=parameters.DEMO_TEETH)
    p.add_argument("--h", type=int, default=DEFAULTS["h"])
    p.add_argument(
        "--engines",
        nargs="+",
        default=["launcher", "reference"],
        type=engines.argument,
    )
    p.add_argument(
        "--dts", type=float, nargs="+", default=[DEFAULTS["dt"] * k for k in (2, 1, 0.5, 0.25)]
    )
    p.add_argument("--lengths", type=int, nargs="+", default=[50, 100, 200, 500, 1000])
    p.add_argument("--equilibrate", type=int, default=DEFAULTS["equilibrate"])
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
    "f",
    "s",
    "h",
    "dt",
    "cycles",
    "status",
    "flow",
    "err",
    "difference",
    "difference_err",
    "wall_time",
    "message",
]


def run(args):
    for length in args.lengths:
        if length <= 0 or length % (SMALL_BLOCK * GROUPS):
            print(
                f"error_vs_runtime: --lengths {length}: each length must be a positive multiple "
                f"of {SMALL_BLOCK * GROUPS} cycles",
                file=sys.stderr,
            )
            return 2
    if any(dt <= 0 for dt in args.dts):
        print("error_vs_runtime: --dts must be positive", file=sys.stderr)
        return 2
    out = args.out
    if args.redraw:
        table = out / "error_vs_runtime.csv"
        if not table.exists():
            print(f"error_vs_runtime: {table} is missing: nothing to redraw", file=sys.stderr)
            return 2
        rows = figures.read_table(table)
        figures.save(plot(rows), out / "error_vs_runtime.png")
        print(f"drew {out / 'error_vs_runtime.png'}")
        return 0
    out.mkdir(parents=True, exist_ok=True)
    scene = dict(f=args.f, s=args.s, h=args.h)
    longest = max(args.lengths)
    rows = []
    for engine in [engines.get(name) for name in args.engines]:
        runs = {}
        for dt in sorted(args.dts):
            print(
                f"{engine.name}: dt = {dt}, {args.equilibrate} + {longest} cycles ...", flush=True
            )
            values, wall, failure = run_one(
                engine, scene, dt, longest, args.equilibrate, out / f"{engine.name}_dt{dt}"
            )
            runs[dt] = (values, wall, failure)
        finest = (
            min(dt for dt in runs if runs[dt][0] is not None)
            if any(r[0] is not None for r in runs.values())
            else None
        )
        best = prefix_stats(runs[finest][0], longest) if finest else (np.nan, np.nan)
        for dt, (values, wall, failure) in runs.items():
            for length in sorted(args.lengths):
                row = dict(
                    engine=engine.name,
                    **scene,
                    dt=dt,
                    cycles=length,
                    status="ok" if values else "failed",
                    message=failure,
                )
                if values:
                    v, e = prefix_stats(values, length)
                    row.update(
                        flow=v,
                        err=e,
                        difference=abs(v - best[0]),
                        difference_err=float(np.hypot(e, best[1])),
                        wall_time=wall * (args.equilibrate + length) / (args.equilibrate + longest),
                    )
                rows.append(row)
    figures.write_table(out / "error_vs_runtime.csv", rows, FIELDS)
    figures.save(plot(rows), out / "error_vs_runtime.png")
    print_table(rows)
    print(f"\nwrote {out / 'error_vs_runtime.csv'} and {out / 'error_vs_runtime.png'}")
    return 0


def print_table(rows):
    print(
        f"\n{'engine':9s} {'dt':>8s} {'cycles':>6s} {'flow':>9s} {'err':>8s} {'|diff|':>8s} "
        f"{'wall s':>7s}"
    )
    for r in rows:
        if r["status"] != "ok":
            print(f"{r['engine']:9s} {r['dt']:8g} {r['cycles']:6d}   failed: {r['message']}")
            continue
        print(
            f"{r['engine']:9s} {r['dt']:8g} {r['cycles']:6d} {r['flow']:+9.5f} {r['err']:8.5f} "
            f"{r['difference']:8.5f} {r['wall_time']:7.1f}"
        )


def plot(rows):
    """The block error (solid) and the distance from the reference run (dotted, open markers)
    against wall time, per engine and dt; a difference of exactly 0 (the reference run itself)
    has no place on the logarithmic axis and is left out."""
    fig, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    markers = {"launcher": "o", "plugin": "s", "reference": "^"}
    for engine in sorted({r["engine"] for r in rows}):
        for dt in sorted({r["dt"] for r in rows}):
            sel = [
                r for r in rows if r["engine"] == engine and r["dt"] == dt and r["status"] == "ok"
            ]
            if not sel:
                continue
            (line,) = ax.loglog(
                [r["wall_time"] for r in sel],
                [r["err"] for r in sel],
                marker=markers.get(engine, "o"),
                label=f"{engine}, dt = {dt:g} τ",
            )
            apart = [r for r in sel if r["difference"] > 0]
            ax.loglog(
                [r["wall_time"] for r in apart],
                [r["difference"] for r in apart],
                ls=":",
                marker=markers.get(engine, "o"),
                mfc="none",
                color=line.get_color(),
            )
    ax.axhline(CONTOUR_INTERVAL, color="k", lw=0.8, ls="--")
    ax.text(
        0.02,
        CONTOUR_INTERVAL * 1.06,
        f"the paper's contour interval, {CONTOUR_INTERVAL:g} σ/τ",
        fontsize=7,
        transform=ax.get_yaxis_transform(),
    )
    scene = rows[0] if rows else {}
    ax.set_xlabel("wall time of the run (s, one core)")
    ax.set_ylabel("error of the overall flow (σ/τ)")
    ax.set_title(
        f"f = {scene.get('f', 0):g}/τ, s = {scene.get('s', 0):g}, h = {scene.get('h', 0):g}; "
        "solid: the block error (one standard error of 10 block means)\n"
        "dotted, open markers: |difference from the run at the finest dt and longest length|",
        fontsize=8,
    )
    ax.legend(fontsize=6)
    return fig
