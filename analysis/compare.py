# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis compare A B: whether two runs of the same sweeps agree within their errors,
point by point (the same figures on two engines, or from other seeds)."""

import argparse
import functools
import math
import sys
from pathlib import Path

import numpy as np

from analysis import api, paths, uncertainty
from analysis.sweep.grid import EXIT_BAD_INPUT, UsageError
from analysis.sweep.store import RESULT_FIELDS

DESCRIPTION = """\
A and B are sweep directories (their results.csv) or the output of reproduce or figure (the
sweeps/NAME directories under it, e.g. runs/reproduce/full_target0.0065); two sweep directories
are compared whatever their names, two outputs sweep by sweep. Point by point, over the points
both finished: z = (flow_A - flow_B) / sqrt(err_A^2 + err_B^2). Beside its rms and tails stands
what honest errors give: the same numbers of replicas per point, each replica's own error exact,
combined by the harness's estimator (the half-width of a 68 % interval with the Student factor
of few replicas, never below the within-run error: docs/errors.md), so that z of honest errors
has an rms below 1 (0.85 for 4 replicas against 4); for single runs z is standard normal. The
runs must be independent (other seeds, or other engines, whose initial states differ). Points
whose error either run marks as a lower bound (converged False) are listed apart and left out of
the statistics; so are points without flow (both errors below 1e-6: a layer that does not leave
the base).

    python3 -m analysis compare runs/kernel/full_target0.0065 runs/lammps/full_target0.0065"""

# below this combined error a point has no flow to compare (a layer resting on the base: its flow
# is round-off, its error smaller still)
NO_FLOW = 1e-6
# draws of the honest reference per pair of replica numbers: its rms to about 1 %
DRAWS = 4000


def add_parser(sub):
    p = sub.add_parser(
        "compare",
        help="whether two runs of the same sweeps agree within their errors",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("a", type=paths.caller_path, help="a sweep directory or a reproduce output")
    p.add_argument("b", type=paths.caller_path, help="the same for the other run")
    p.add_argument("--worst", type=int, default=3, help="the largest |z| listed per sweep")
    p.set_defaults(run=run)


def sweeps(path: Path, argument: str) -> dict:
    """The sweep directories in path by name: path itself if it holds results.csv, else the
    directories sweeps/NAME (or NAME) under it that do."""
    if (path / "results.csv").is_file():
        return {path.name: path}
    base = path / "sweeps" if (path / "sweeps").is_dir() else path
    found = {d.name: d for d in sorted(base.iterdir()) if (d / "results.csv").is_file()}
    if not found:
        raise UsageError(f"{argument} = {path}: no results.csv there nor in sweeps/NAME/ under it")
    return found


def read_points(directory: Path) -> dict:
    """The finished points of a sweep, keyed by their parameters: flow, err, converged, flag."""
    points = {}
    for r in api.load_sweep(directory, as_rows=True):
        if r["status"] != "ok":
            continue
        key = tuple(
            (k, v) for k, v in r.items() if k not in RESULT_FIELDS and k not in ("point", "dir")
        )
        points[key] = dict(
            flow=float(r["flow"]),
            err=float(r["err"]),
            converged=r["converged"] == "True",
            flag=r["flag"] or "",
            replicas=int(r["replicas"] or 1),
        )
    return points


def z_score(a: dict, b: dict) -> float:
    """The difference of two points' flows in units of their combined error."""
    return (a["flow"] - b["flow"]) / math.hypot(a["err"], b["err"])


def _replica_estimate(x: float) -> uncertainty.Estimate:
    return uncertainty.Estimate(x, 1.0, 1.0, 1000, 1000.0, 0.0, True, "", 1.0)


def _point(rng, replicas: int) -> uncertainty.Combined:
    return uncertainty.combine_replicas(
        [_replica_estimate(x) for x in rng.normal(0.0, 1.0, replicas)], pool=True
    )


@functools.lru_cache(maxsize=None)
def honest_z(replicas_a: int, replicas_b: int) -> np.ndarray:
    """z of two points of the same flow whose replicas' own errors are exact (each replica's
    value normal about the truth with its stated error), each point combined by the harness's
    estimator as a target-error run combines it: DRAWS samples, the same for every call."""
    rng = np.random.default_rng(replicas_a * 1000 + replicas_b)
    z = np.empty(DRAWS)
    for i in range(DRAWS):
        a, b = _point(rng, replicas_a), _point(rng, replicas_b)
        z[i] = (a.value - b.value) / math.hypot(a.error, b.error)
    return z


def agreement(z: list, replicas: list) -> dict:
    """What a sample of z scores says about the errors behind them: its mean, its rms and the
    rms's own sampling error, the counts beyond 2 and 3; and the same from honest errors with
    the same replica numbers per point (honest_z): their rms and expected counts."""
    n = len(z)
    if n == 0:
        return dict(n=0)
    reference = [honest_z(*r) for r in replicas]
    z2 = np.array(z) ** 2
    return dict(
        n=n,
        mean=float(np.mean(z)),
        rms=math.sqrt(z2.mean()),
        rms_error=math.sqrt(z2.var() / n) / (2 * math.sqrt(z2.mean())) if z2.mean() > 0 else 0.0,
        over2=int(np.sum(z2 > 4)),
        over3=int(np.sum(z2 > 9)),
        honest_rms=math.sqrt(np.mean([np.mean(r**2) for r in reference])),
        expected2=float(sum(np.mean(np.abs(r) > 2) for r in reference)),
        expected3=float(sum(np.mean(np.abs(r) > 3) for r in reference)),
    )


def compare(points_a: dict, points_b: dict) -> dict:
    """The comparison of one sweep's two runs: the z scores of the points with converged errors
    and flow (z, with their keys and flags; replicas, the replica numbers of each), of the
    unconverged ones (lower bounds), the numbers of points without flow and of points only one
    run finished, and the parameters that vary over the points (varying)."""
    both = [k for k in points_a if k in points_b]
    out = dict(z=[], replicas=[], unconverged=[], no_flow=0)
    out["unmatched"] = len(points_a) + len(points_b) - 2 * len(both)
    # the parameters that tell the points apart (the sweep's grid)
    names = [k for k, _ in both[0]] if both else []
    out["varying"] = {k for k in names if len({dict(p)[k] for p in both}) > 1}
    for key in both:
        a, b = points_a[key], points_b[key]
        if math.hypot(a["err"], b["err"]) < NO_FLOW:
            out["no_flow"] += 1
        elif a["converged"] and b["converged"]:
            out["z"].append((z_score(a, b), key, a["flag"], b["flag"]))
            out["replicas"].append((a["replicas"], b["replicas"]))
        else:
            out["unconverged"].append((z_score(a, b), key, a["flag"], b["flag"]))
    return out


def _name(key, varying) -> str:
    return " ".join(f"{k}={v}" for k, v in key if k in varying) or "the one point"


def _stats(s: dict) -> str:
    if s["n"] == 0:
        return "no point with flow and converged errors in both"
    return (
        f"{s['n']} points: z mean {s['mean']:+.2f}, rms {s['rms']:.2f} +- {s['rms_error']:.2f} "
        f"(honest errors: {s['honest_rms']:.2f}), |z| > 2 at {s['over2']} (honest: "
        f"{s['expected2']:.1f}), |z| > 3 at {s['over3']} (honest: {s['expected3']:.1f})"
    )


def report(results: dict, worst: int) -> str:
    lines, everything, replicas = [], [], []
    for name, c in results.items():
        z = [x[0] for x in c["z"]]
        everything += z
        replicas += c["replicas"]
        lines.append(f"{name}: {_stats(agreement(z, c['replicas']))}")
        extra = [f"{c['no_flow']} without flow"] if c["no_flow"] else []
        if c["unmatched"]:
            extra.append(f"{c['unmatched']} finished in one run only")
        if extra:
            lines.append("    " + ", ".join(extra))
        for zk, key, fa, fb in sorted(c["z"], key=lambda x: -abs(x[0]))[:worst]:
            flags = "; ".join(f for f in (fa and f"A: {fa}", fb and f"B: {fb}") if f)
            lines.append(
                f"    z {zk:+.2f}  {_name(key, c['varying'])}" + (f"  ({flags})" if flags else "")
            )
        for zk, key, fa, fb in c["unconverged"]:
            lines.append(
                f"    lower bound: z {zk:+.2f}  {_name(key, c['varying'])}  (A: {fa or '-'}; B: {fb or '-'})"
            )
    if len(results) > 1:
        lines.append(f"all: {_stats(agreement(everything, replicas))}")
    return "\n".join(lines)


def run(args):
    try:
        a, b = sweeps(args.a, "a"), sweeps(args.b, "b")
        if (args.a / "results.csv").is_file() and (args.b / "results.csv").is_file():
            b = {args.a.name: args.b}  # two sweep directories: compared whatever their names
        names = [n for n in a if n in b]
        if not names:
            raise UsageError(
                f"a and b hold no sweep of the same name (a: {sorted(a)}, b: {sorted(b)})"
            )
        if args.worst < 0:
            raise UsageError(f"--worst = {args.worst} is not allowed; it must be an integer >= 0")
        results = {n: compare(read_points(a[n]), read_points(b[n])) for n in names}
    except UsageError as e:
        print(f"compare: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(report(results, args.worst))
    return 0
