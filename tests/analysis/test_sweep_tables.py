# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The tables: results.csv holds each point's parameters and overall results, profiles.csv each
level with grains, both exactly as in the point's summary.json; the same on the plugin engine,
on 2 ranks per point, and on the reference kernel (skipped while it is not built)."""

import json
import sys
from pathlib import Path

import pytest

from analysis import engines
from analysis.results import Summary

sys.path.insert(0, str(Path(__file__).resolve().parent))  # helpers, any import mode
from test_sweep import TINY, point_dirs, read_csv, run_sweep, without  # noqa: E402


def check_tables(out, grid_names, set_values):
    results = read_csv(out / "results.csv")
    profiles = read_csv(out / "profiles.csv")
    dirs = point_dirs(out)
    assert [r["dir"] for r in results] == [d.name for d in dirs]
    assert list(results[0])[: 2 + len(grid_names)] == ["point", "dir", *grid_names]
    n_levels = 0
    for r in results:
        d = out / "points" / r["dir"]
        point = json.loads((d / "point.json").read_text())
        summary = Summary.load(d).data
        assert r["status"] == "ok" and r["error"] == ""
        assert {k: r[k] for k in point["params"]} == point["params"]
        assert {k: r[k] for k in set_values} == set_values
        assert float(r["flow"]) == summary["overall"]["v"]
        assert float(r["err"]) == summary["overall"]["err"]
        assert float(r["dt_used"]) == summary["dt_used"] and r["retry"] == ""
        assert int(r["blocks_done"]) == summary["blocks_done"] == summary["blocks"]
        assert int(r["levels_used"]) == summary["levels_used"]
        assert float(r["wall_time"]) > 0
        # every parameter also reached the engine (the summary records what the run used)
        for k, v in point["params"].items():
            if k in summary["parameters"] and isinstance(summary["parameters"][k], (int, float)):
                assert summary["parameters"][k] == pytest.approx(float(v), rel=1e-12), k
        levels = [l for l in summary["levels"] if l["blocks_used"] > 0 and l["count"] > 0]
        assert levels, "a scene has grains at some level"
        mine = [p for p in profiles if p["point"] == r["point"]]
        assert len(mine) == len(levels)
        for p, l in zip(mine, levels):
            assert {k: p[k] for k in point["params"]} == point["params"]
            assert int(p["level"]) == l["level"] and int(p["blocks_used"]) == l["blocks_used"]
            for k in ("z", "v", "err", "count", "density"):
                # a level with one block of values has no error estimate: null, empty in the table
                if l[k] is None:
                    assert p[k] == "", (r["dir"], k)
                else:
                    assert float(p[k]) == l[k], (r["dir"], k)
        n_levels += len(levels)
    assert len(profiles) == n_levels


def test_tables_match_summaries(tmp_path):
    out = tmp_path / "sweep"
    run_sweep(
        "--grid",
        "s=5,20",
        "gamma_s=0,5",
        "--set",
        *TINY,
        "--workers",
        "2",
        "--out",
        out,
        "--quiet",
        check=0,
    )
    check_tables(out, ["s", "gamma_s"], {"width": "20", "h": "2", "cycles": "4", "f": "1"})
    flows = {r["dir"]: r["flow"] for r in read_csv(out / "results.csv")}
    assert len(set(flows.values())) == 4, "different parameters, different flows"


def test_plugin_engine_and_two_ranks(tmp_path):
    ref = tmp_path / "launcher"
    run_sweep(
        "--grid", "s=5,10", "--set", *TINY, "--workers", "2", "--out", ref, "--quiet", check=0
    )
    plugin = tmp_path / "plugin"
    run_sweep(
        "--grid",
        "s=5,10",
        "--set",
        *TINY,
        "--engine",
        "plugin",
        "--workers",
        "2",
        "--out",
        plugin,
        "--quiet",
        check=0,
    )
    check_tables(plugin, ["s"], {"h": "2"})
    # launcher and plugin host run the same styles: identical results
    assert without(read_csv(plugin / "results.csv"), "wall_time") == without(
        read_csv(ref / "results.csv"), "wall_time"
    )
    two = tmp_path / "np2"
    run_sweep("--grid", "s=5", "--set", *TINY, "--np", "2", "--out", two, "--quiet", check=0)
    check_tables(two, ["s"], {"h": "2"})
    # another decomposition sums forces in another order: the same scene to round-off growth
    # only, so only the grain count and the protocol must agree exactly
    a = Summary.load(two / "points" / "p0000_s5").data
    b = Summary.load(ref / "points" / "p0000_s5").data
    assert (a["grains"], a["blocks_done"], a["steps_per_cycle"]) == (
        b["grains"],
        b["blocks_done"],
        b["steps_per_cycle"],
    )


def test_reference_engine(tmp_path):
    exe = engines.paths().get("reference") or ""
    if not exe or not Path(exe).is_file():
        pytest.skip("reference kernel not built (engines.paths()['reference'] is empty or missing)")
    out = tmp_path / "sweep"
    run_sweep(
        "--grid",
        "s=5,10",
        "--set",
        *TINY,
        "--engine",
        "reference",
        "--workers",
        "2",
        "--out",
        out,
        "--quiet",
        check=0,
    )
    check_tables(out, ["s"], {"h": "2"})
