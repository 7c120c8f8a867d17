# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The harness from Python (a notebook, a script): run one scene point and get its Summary, and
load a finished sweep as a table (a pandas DataFrame where python3-pandas is installed, a list of
dicts otherwise). See docs/python_api.md."""

import csv
from pathlib import Path

from analysis import cost, engines, parameters, results
from analysis.sweep import core, store


def run(out, engine="launcher", ranks=1, timeout=None, **params) -> results.Summary:
    """Runs the scene with the given deck variables (the deck's defaults for the others) into
    directory out (relative to the current directory) on an engine (launcher, plugin,
    plugin:YEAR, reference), on ranks MPI ranks, and returns its Summary. The run asks for no
    restart files (parameters.no_restarts), and is stopped after `timeout` seconds (default:
    cost.timeout of its estimated cost). A run that did not finish raises RuntimeError saying how it ended (the tag
    of its stop and the engine's message); its summary, if any, stays in out."""
    unknown = sorted(set(params) - set(parameters.SPECS))
    if unknown:
        raise ValueError(
            f"unknown deck variable(s) {', '.join(unknown)}; the variables of "
            f"inputs/parameters.lmp: {', '.join(sorted(parameters.SPECS))}"
        )
    chosen = engines.get(engine)
    if timeout is None:
        estimate = cost.seconds({**parameters.defaults(), **params}, chosen, ranks)
        timeout = cost.timeout(estimate)
    params = {**params, **parameters.no_restarts(chosen)}
    outcome = chosen.run_scene(params, Path(out).resolve(), ranks=ranks, timeout=timeout)
    return outcome.check().summary()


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
