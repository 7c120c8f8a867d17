# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The harness from Python (a notebook, a script): run one scene point and get its Summary, or
a point as its replicas (and to a target error) and get its measured record, and load a finished
sweep as a table (a pandas DataFrame where python3-pandas is installed, a list of dicts
otherwise). See docs/python_api.md."""

import csv
import os
import time
from pathlib import Path

from analysis import cost, engines, parameters, precision, replicas, results
from analysis.sweep import core, store


def run(
    out,
    engine="launcher",
    ranks=1,
    timeout=None,
    target_error=None,
    target_level_error=None,
    max_cycles=None,
    **params,
) -> results.Summary:
    """Runs the scene with the given deck variables (the deck's defaults for the others) into
    directory out (relative to the current directory) on an engine (launcher, plugin,
    plugin:YEAR, reference), on ranks MPI ranks, and returns its Summary. With target_error (and
    target_level_error, on the levels) the run stops once its own error from its per-cycle series
    is at most that, at most max_cycles cycles (precision.MAX_CYCLES): one run, whose error no
    replica checks (point() runs replicas). The run asks for no restart files
    (parameters.no_restarts), and is stopped after `timeout` seconds (default: cost.timeout of its
    estimated cost). A run that did not finish raises RuntimeError saying how it ended (the tag
    of its stop and the engine's message); its summary, if any, stays in out."""
    plan = _plan(
        1 if target_error is not None else None, target_error, target_level_error, max_cycles, 1
    )
    _run(out, engine, ranks, timeout, plan, params)
    return results.Summary.load(Path(out).resolve())


def point(
    out,
    engine="reference",
    ranks=1,
    timeout=None,
    replicas=None,
    target_error=None,
    target_level_error=None,
    max_cycles=None,
    max_replicas=None,
    **params,
) -> dict:
    """Runs a point as its replicas (seeds derived from its seed) into directory out (replica 0
    in out, replica k in out/replicaK), `replicas` of them (default 1; precision.REPLICAS with a
    target) of the protocol's length, or with target_error until the point's error (their
    combination) is at most target_error, continued or with replicas added, each replica at most
    max_cycles cycles, at most max_replicas of them. Returns the point's measured record, what a
    sweep's done.json holds (replicas.point_result: flow, err, converged, reason, flag,
    error_from, stopped_by, replicas, cycles_used, start, tau, cycles_needed, block_flow,
    block_err, levels, runs). Bad values raise ValueError naming them; a replica that did not
    finish raises RuntimeError as run() does."""
    plan = _plan(replicas, target_error, target_level_error, max_cycles, max_replicas)
    return _run(out, engine, ranks, timeout, plan, params)


def _plan(count, target_error, target_level_error, max_cycles, max_replicas) -> replicas.Plan:
    if target_error is None:
        if target_level_error is not None or max_cycles is not None:
            raise ValueError("target_level_error and max_cycles need a target_error")
        return replicas.Plan(replicas=count or 1)
    return replicas.Plan(
        target=precision.Target(
            target_error,
            target_level_error,
            precision.MAX_CYCLES if max_cycles is None else max_cycles,
            precision.REPLICAS if count is None else count,
            precision.MAX_REPLICAS if max_replicas is None else max_replicas,
        )
    )


def _run(out, engine, ranks, timeout, plan: replicas.Plan, params) -> dict:
    """Runs a point's replicas into out (replicas.PointRun): its measured record."""
    unknown = sorted(set(params) - set(parameters.SPECS))
    if unknown:
        raise ValueError(
            f"unknown deck variable(s) {', '.join(unknown)}; the variables of "
            f"inputs/parameters.lmp: {', '.join(sorted(parameters.SPECS))}"
        )
    chosen = engines.get(engine)
    values = {**parameters.defaults(), **params}
    replicas.check(values, plan, chosen)
    if timeout is None:
        longest = {**values, "cycles": replicas.run_cycles(values, plan)[0]}
        # the replicas run side by side, sharing the cores
        most = plan.target.max_replicas if plan.target else plan.replicas
        crowd = max(1.0, most * ranks / (os.cpu_count() or 1))
        timeout = cost.timeout(cost.seconds(longest, chosen, ranks)) * crowd
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    for k in replicas.claims(out):
        replicas.release(out, k)
    (out / replicas.DECISION).unlink(missing_ok=True)
    run = replicas.PointRun(
        chosen, {**params, **parameters.no_restarts(chosen)}, out, plan, ranks, timeout=timeout
    )
    run.start()
    try:
        while not run.poll():
            time.sleep(0.05)
    finally:
        run.stop()
    try:
        rec = run.result()
    except replicas.Failed as f:
        kind = f.ending.kind if f.ending else "error"
        message = f.ending.message if f.ending else f.reason
        tail = "\n".join(store.tail(f.rdir / "output.txt", 30))
        raise RuntimeError(
            f"engine run in {f.rdir} ended {kind} (exit status {f.returncode}): {message}\n{tail}"
        )
    return rec


def _value(text):
    """A table cell as a number where it is one ('' becomes None)."""
    if text == "":
        return None
    for number in (int, float):
        try:
            return number(text)
        except ValueError:
            pass
    return text


def _table(rows, as_rows):
    if not as_rows:
        try:
            import pandas
        except ImportError:
            pass
        else:
            return pandas.DataFrame(rows)
    return rows


def load_sweep(directory, profiles=False, as_rows=False):
    """The table of a sweep directory (python3 -m analysis sweep --out DIR): one row per point
    (results.csv: point, dir, the parameters, flow, err, blocks_done, levels_used, dt_used,
    wall_time, status, retry, error), or with profiles=True one row per point and level with grains
    (profiles.csv). Numbers are numbers; a pandas DataFrame where pandas is importable (and
    as_rows is False), else a list of dicts."""
    path = Path(directory) / ("profiles.csv" if profiles else "results.csv")
    if not path.exists():
        raise FileNotFoundError(
            f"{path} is missing: {directory} is no sweep directory (or the "
            "sweep has not started)"
        )
    with open(path, newline="") as fh:
        rows = [{k: _value(v) for k, v in r.items()} for r in csv.DictReader(fh)]
    return _table(rows, as_rows)


def sweep_summaries(directory) -> dict:
    """Summary of every finished point of a sweep, by its directory name: the points of the
    sweep its sweep.json records whose marker says they finished (a directory under points/
    that is no point of this sweep, or holds another point's marker, is left out)."""
    sweep = core.Sweep.load(Path(directory).resolve())
    out = {}
    for p in sweep.points:
        pdir = sweep.point_dir(p)
        rec = store.load_marker(p, pdir) if pdir.exists() else None
        if rec is not None and rec["status"] == "ok":
            out[p.name] = results.Summary.load(pdir)
    return out
