# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis stability: the largest stable time step per regime, and how the error
grows on the way there (docs/stability.md: the cases, the measures, the table).

    python3 -m analysis stability [--cases CASE ... | all] [--engine launcher|plugin[:YEAR]|reference]
        [--out runs/stability] [--quick] [--dts DT ...] [--refine N] [--jobs J] [--list]

Exit status 0 when the suite ran (whatever it found), 1 when the engine is unavailable, 2 for
bad arguments. The package: cases (data), families/ (one class per case family: scene, energy,
impact, creep), search (ladder, bracket, bisection, verdicts), report (CSV, plots, tables)."""

import argparse
import math
import sys
import time
from dataclasses import asdict
from pathlib import Path

from analysis import engines
from analysis.stability.cases import CASE_BY_NAME, CASES, FULL, QUICK, QUICK_CASES, Settings
from analysis.stability.report import fmt, summary_table, write_outputs
from analysis.stability.search import run_case


def positive_float(text):
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number")
    if not (math.isfinite(x) and x > 0.0):
        raise argparse.ArgumentTypeError(f"{text!r}: a time step must be a finite number > 0")
    return x


def integer_at_least(low):
    def parse(text):
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer")
        if n < low:
            raise argparse.ArgumentTypeError(f"{text!r} must be >= {low}")
        return n

    return parse


def add_parser(sub):
    p = sub.add_parser(
        "stability",
        help="largest stable time step per regime, and the error growth before it",
        description="Runs each case at increasing dt (then bisects the stability limit) and "
        "reports the largest stable dt, the error at dt = 0.005 and a safe dt. "
        "Cases: " + ", ".join(c.name for c in CASES) + ".",
    )
    p.add_argument(
        "--cases",
        nargs="+",
        metavar="CASE",
        choices=[c.name for c in CASES] + ["all"],
        help=f"cases to run (default: all; with --quick: {' '.join(QUICK_CASES)})",
    )
    p.add_argument("--engine", type=engines.argument, default="launcher")
    p.add_argument("--out", default="runs/stability", help="output directory")
    p.add_argument(
        "--quick",
        action="store_true",
        help="shorter runs, fewer phases and bisection steps, fewer cases (~1 min)",
    )
    p.add_argument(
        "--dts",
        nargs="+",
        type=positive_float,
        metavar="DT",
        help="dt ladder for every case (default: per case, 0.00125 ... 0.04)",
    )
    p.add_argument(
        "--refine",
        type=integer_at_least(0),
        default=None,
        help="bisection steps on the stability limit (default 4; --quick 3)",
    )
    p.add_argument(
        "--jobs", type=integer_at_least(1), default=1, help="runs side by side (default 1)"
    )
    p.add_argument("--list", action="store_true", help="list the cases and exit")
    p.set_defaults(run=run)


def run(args):
    if args.list:
        for c in CASES:
            print(f"{c.name:12s} {c.family:7s} {c.description}")
        return 0
    engine = engines.get(args.engine)
    why = engine.missing()
    if why:
        print(f"stability: engine {args.engine} is unavailable: {why}", file=sys.stderr)
        return 1
    settings = QUICK if args.quick else FULL
    if args.refine is not None:
        settings = Settings(**{**asdict(settings), "refine": args.refine})
    names = args.cases or (list(QUICK_CASES) if args.quick else ["all"])
    if "all" in names:
        names = [c.name for c in CASES]
    cases = [CASE_BY_NAME[n] for n in dict.fromkeys(names)]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(
        f"stability suite: {len(cases)} cases on the {args.engine} engine "
        f"({'quick' if args.quick else 'full'}) into {out}",
        flush=True,
    )
    start = time.time()
    results = run_suite(cases, engine, out, settings, jobs=args.jobs, dts=args.dts)
    wall = time.time() - start
    write_outputs(results, out, engine.name, settings, wall)
    print()
    print(summary_table(results))
    print(
        f"\nwall time {wall:.0f} s; per case CSV and plot in {out}/CASE/, "
        f"tables in {out}/summary.csv, summary.json, summary.txt"
    )
    return 0


def run_suite(cases, engine, out, settings, jobs=1, dts=None, log=None):
    log = log or (lambda m: print(m, flush=True))
    results = []
    for c in cases:
        t0 = time.time()
        r = run_case(c, engine, out, settings, jobs=jobs, dts=dts, log=log)
        results.append(r)
        log(
            f"  {c.name:12s} stable <= {fmt(r.dt_stable)}  unstable {fmt(r.dt_unstable)}  "
            f"err(0.005) {fmt(r.error_at_0005)}  ({time.time() - t0:.1f} s)"
        )
    return results
