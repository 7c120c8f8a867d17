# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The Python API (analysis/api.py): the example of docs/python_api.md runs as written, the
tables it loads hold what the sweep's points measured (its own points only), everything works
without pandas, and a run is stopped at the cost model's timeout."""

import builtins
import os
import re
import shutil
import subprocess
import sys

import pytest

from analysis import api, cost, engines, results

DOC = engines.REPO / "docs" / "python_api.md"
TINY = dict(s=10, h=2, width=20, cycles=4, equilibrate=2, blocks=2)


def blocks(kind):
    return re.findall(rf"```{kind}\n(.*?)```", DOC.read_text(), re.S)


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    """The directory in which the document's commands and its Python example ran."""
    cwd = tmp_path_factory.mktemp("doc")
    env = {
        **os.environ,
        "PYTHONPATH": str(engines.REPO),
        "SAWTOOTH_BUILD": str(engines.build_dir()),
    }
    for command in blocks("sh"):
        subprocess.run(command, shell=True, cwd=cwd, env=env, check=True, timeout=600)
    (python,) = blocks("python")
    proc = subprocess.run(
        [sys.executable, "-c", python],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    return cwd, proc.stdout


def test_the_documented_example_runs(example):
    cwd, stdout = example
    s = results.Summary.load(cwd / "runs" / "api-point")
    v, err = s.flow
    assert f"flow {v:+.4f} +- {err:.4f} in 400 steps per cycle" in stdout
    # one line per sweep point, in grid order, each with the flow its summary holds
    for s_teeth in (5, 10):
        point = next((cwd / "runs" / "api-sweep" / "points").glob(f"p*_s{s_teeth}"))
        flow, _ = results.Summary.load(point).flow
        assert f"{s_teeth} {flow!r} " in stdout


@pytest.mark.parametrize("without_pandas", [False, True])
def test_load_sweep_holds_what_the_points_measured(example, monkeypatch, without_pandas):
    if without_pandas:
        real_import = builtins.__import__

        def refuse(name, *args, **kw):
            if name == "pandas":
                raise ImportError("no pandas here")
            return real_import(name, *args, **kw)

        monkeypatch.setattr(builtins, "__import__", refuse)
    else:
        pytest.importorskip("pandas")
    sweep = example[0] / "runs" / "api-sweep"
    table = api.load_sweep(sweep)
    rows = table if without_pandas else table.to_dict("records")
    assert isinstance(table, list) == without_pandas
    assert [r["s"] for r in rows] == [5, 10] and all(r["status"] == "ok" for r in rows)
    summaries = api.sweep_summaries(sweep)
    for r in rows:
        s = summaries[r["dir"]]
        assert (r["flow"], r["err"]) == s.flow and r["h"] == 2 and r["blocks_done"] == 4
    profiles = api.load_sweep(sweep, profiles=True, as_rows=True)
    assert [(p["point"], p["level"]) for p in profiles] == [
        (r["point"], l.level) for r in rows for l in summaries[r["dir"]].levels()
    ]


def test_run_names_a_stop_and_an_unknown_variable(tmp_path):
    with pytest.raises(RuntimeError, match=r"overlap_limit"):
        api.run(tmp_path / "stopped", overlap_limit=0.99, **TINY)
    assert results.Summary.load(tmp_path / "stopped").stop["tag"] == "overlap_limit"
    with pytest.raises(ValueError, match="cylces"):
        api.run(tmp_path / "typo", cylces=4)
    assert not (tmp_path / "typo").exists()


def test_sweep_summaries_holds_the_sweeps_points_only(example, tmp_path):
    """A directory under points/ that is no point of the sweep (a stray copy), or a point whose
    marker is another point's, is not one of its summaries."""
    sweep = tmp_path / "api-sweep"
    shutil.copytree(example[0] / "runs" / "api-sweep", sweep)
    points = sorted((sweep / "points").glob("p*"))
    shutil.copytree(points[0], sweep / "points" / "p9999_stray")
    shutil.copy(points[0] / "done.json", points[1] / "done.json")  # the other point's marker
    assert sorted(api.sweep_summaries(sweep)) == [points[0].name]


def test_run_is_stopped_at_the_cost_models_timeout(tmp_path, monkeypatch):
    """api.run without a timeout stops a run at cost.timeout of its estimate (made tiny here)."""
    monkeypatch.setattr(cost, "timeout", lambda estimate: 0.01)
    with pytest.raises(RuntimeError, match="ended timeout"):
        api.run(tmp_path / "slow", **TINY)
