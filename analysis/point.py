# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis point: one point of the scene as its replicas (api.point), to a target
error if asked, and what it measured: the honest value and error of the overall flow and of each
level, whether they converged, how the point stopped, its replicas and cycles."""

import argparse
import sys

from analysis import api, engines, parameters, paths
from analysis.sweep import cli, grid
from analysis.sweep.grid import EXIT_BAD_INPUT, UsageError

DESCRIPTION = """\
One point of the scene deck (any deck variables, --set NAME=VALUE) run as R replicas with seeds
derived from its seed, side by side, and its value and error from their combination; with
--target-error E its replicas are stopped through their control files once the error of the
overall flow is at most E (or continued, or more replicas added; each at most --max-cycles).
Replica 0 runs in --out, replica k in --out/replicaK. docs/errors.md says how the error is made.

    python3 -m analysis point --set h=4 s=10 f=0.5 --engine reference --target-error 0.0065 \\
        --out runs/point"""


def add_parser(sub):
    p = sub.add_parser(
        "point",
        help="one point as its replicas, to a target error",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    cli.add_assignments(p, "--set", "deck values")
    p.add_argument("--engine", type=engines.argument, default="reference")
    p.add_argument("--np", type=int, default=1, help="MPI ranks per replica (LAMMPS engines)")
    p.add_argument("--timeout", type=float, default=None, help="seconds per replica")
    p.add_argument(
        "--out", required=True, type=paths.caller_path, help="the point's directory (runs/NAME)"
    )
    cli.add_precision_options(p)
    p.set_defaults(run=run)


def run(args):
    try:
        plan = cli.precision_plan(args)
        values = {}
        for name, text in cli.assigned(args.set, "--set"):
            values[name] = grid.canonical(parameters.SPECS[name], text)
        grid.check_point(values)
        t = plan.target
        rec = api.point(
            args.out,
            args.engine,
            args.np,
            args.timeout,
            replicas=t.replicas if t else plan.replicas,
            target_error=t.error if t else None,
            target_level_error=t.level_error if t else None,
            max_cycles=t.max_cycles if t else None,
            max_replicas=t.max_replicas if t else None,
            **values,
        )
    except (UsageError, ValueError) as e:
        print(f"point: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except RuntimeError as e:
        print(f"point: {e}", file=sys.stderr)
        return 1
    print(report(rec))
    return 0


def report(rec) -> str:
    """The point's record as text."""
    err = "none" if rec["err"] is None else f"{rec['err']:.5f}"
    lines = [
        f"overall flow {rec['flow']:+.5f} +- {err} sigma/tau ({rec['error_from']}, "
        + ("converged" if rec["converged"] else f"not converged: {rec['reason']}")
        + ")",
        f"stopped by {rec['stopped_by']}; {rec['replicas']} replicas, {rec['cycles_used']} cycles"
        + (f"; {rec['flag']}" if rec["flag"] else "")
        + (f": {rec['reason']}" if rec["stopped_by"] == "cap" else ""),
    ]
    if rec.get("start") is not None:
        lines.append(
            f"discarded start {rec['start']} cycles, tau {rec['tau']:.3g} cycles; "
            f"{rec['cycles_needed']:.0f} cycles for an error of {rec['needed_for']:g}"
        )
    for r in rec["runs"]:
        flow = f"{r['flow']:+.5f} +- {r['err']:.5f}" if r.get("flow") is not None else "no estimate"
        lines.append(
            f"  replica {r['replica']} (seed {r['seed']}, {r['dir']}): {r['cycles']} cycles, "
            f"ended by {r['ended_by']}: {flow}"
        )
    lines.append(f"{'level':>5s} {'z':>6s} {'grains':>8s} {'v':>10s} {'error':>9s}  converged")
    for l in rec["levels"]:
        if l["v"] is None:
            continue
        e = "" if l["err"] is None else f"{l['err']:9.5f}"
        lines.append(
            f"{l['level']:5d} {l['z']:6.2f} {l['count']:8.2f} {l['v']:+10.5f} {e:>9s}  "
            f"{'yes' if l['converged'] else 'no'}"
        )
    return "\n".join(lines)
