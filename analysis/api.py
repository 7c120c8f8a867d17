# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The harness from Python (a notebook, a script): run one scene point and get its Summary, and
load a finished sweep as a table (a pandas DataFrame where python3-pandas is installed, a list of
dicts otherwise). See docs/python_api.md."""

import csv
from pathlib import Path

from analysis import engines, parameters, results


def run(out, engine="launcher", ranks=1, timeout=24 * 3600, **params) -> results.Summary:
    """Runs the scene with the given deck variables (the deck's defaults for the others) into
    directory out on an engine (launcher, plugin, plugin:YEAR, reference), on ranks MPI ranks,
    and returns its Summary. A run that did not finish raises RuntimeError saying how it ended (the tag of its
    stop and the engine's message); its summary, if any, stays in out."""
    unknown = sorted(set(params) - set(parameters.SPECS))
    if unknown:
        raise ValueError(
            f"unknown deck variable(s) {', '.join(unknown)}; the variables of "
            f"inputs/parameters.lmp: {', '.join(sorted(parameters.SPECS))}"
        )
    outcome = engines.get(engine).run_scene(params, out, ranks=ranks, timeout=timeout)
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
    (results.csv: point, dir, the parameters, flow, err, blocks_done, levels_used, wall_time,
    status, error), or with profiles=True one row per point and level with grains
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
    """Summary of every finished point of a sweep, by its directory name."""
    out = {}
    for d in sorted((Path(directory) / "points").glob("p*")):
        if (d / "done.json").exists():
            out[d.name] = results.Summary.load(d)
    return out
