# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The tables: results.csv holds each point's parameters and overall results, profiles.csv each
level with grains: the engine's own block values and errors exactly as in the point's
summary.json (block_flow, block_err; block_v, block_err), and the honest value, error and
discarded start from the per-cycle series.npy where the engine writes one (else the block values
again, labelled as such); the same on the plugin engine, on 2 ranks per point, and on the
reference kernel (skipped while it is not built)."""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from analysis import engines, uncertainty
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
        assert float(r["block_flow"]) == summary["overall"]["v"]
        assert float(r["block_err"]) == summary["overall"]["err"]
        assert (r["replicas"], r["stopped_by"]) == ("1", "cycles")
        assert int(r["cycles_used"]) == summary.get("cycles_done", summary["cycles"])
        assert int(r["cycles_used"]) == summary["cycles"]
        series = honest_series(d, summary)
        if series is None:  # an engine without the per-cycle series: its block values, so named
            assert (r["flow"], r["err"]) == (r["block_flow"], r["block_err"])
            assert (r["error_from"], r["converged"], r["start"]) == (
                "blocks of one run",
                "False",
                "",
            )
        else:
            start = int(r["start"])
            assert start >= summary["equilibrate"]
            sums, counts = series
            assert float(r["flow"]) == pytest.approx(
                sums[start:].sum() / counts[start:].sum(), rel=1e-12, abs=1e-15
            )
            est = uncertainty.settled_mean(sums / counts, floor=summary["equilibrate"])
            assert float(r["err"]) == pytest.approx(est.error, rel=1e-12, abs=1e-15)
            assert r["error_from"] == "one run" and r["converged"] == str(est.converged)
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
            for k, name in (("z", "z"), ("v", "block_v"), ("err", "block_err"), ("count", "count")):
                # a level with one block of values has no error estimate: null, empty in the table
                if l[k] is None:
                    assert p[name] == "", (r["dir"], k)
                else:
                    assert float(p[name]) == l[k], (r["dir"], k)
            assert float(p["density"]) == l["density"]
            if series is None:
                assert (p["v"], p["err"]) == (p["block_v"], p["block_err"])
        n_levels += len(levels)
    assert len(profiles) == n_levels


def tiny_sweep(out, *args):
    """A sweep of the TINY scene into out (the sweep command's ARGS besides), which must
    succeed."""
    return run_sweep(*args, "--set", *TINY, "--out", out, "--quiet", check=0)


def honest_series(pdir, summary):
    """(sum of vx, grain-steps) of the overall flow per cycle from series.npy, None without one."""
    if not summary.get("series"):
        return None
    table = np.load(pdir / "series.npy")
    columns = summary["series"]["columns"]
    return table[:, columns.index("sum_vx")], table[:, columns.index("count")]


def test_tables_match_summaries(tmp_path):
    out = tmp_path / "sweep"
    tiny_sweep(out, "--grid", "s=5,20", "gamma_s=0,5", "--workers", "2")
    check_tables(out, ["s", "gamma_s"], {"width": "20", "h": "2", "cycles": "4", "f": "1"})
    flows = {r["dir"]: r["flow"] for r in read_csv(out / "results.csv")}
    assert len(set(flows.values())) == 4, "different parameters, different flows"


def test_plugin_engine_and_two_ranks(tmp_path):
    ref = tmp_path / "launcher"
    tiny_sweep(ref, "--grid", "s=5,10", "--workers", "2")
    plugin = tmp_path / "plugin"
    tiny_sweep(plugin, "--grid", "s=5,10", "--engine", "plugin", "--workers", "2")
    check_tables(plugin, ["s"], {"h": "2"})
    # launcher and plugin host run the same styles: identical results
    assert without(read_csv(plugin / "results.csv"), "wall_time") == without(
        read_csv(ref / "results.csv"), "wall_time"
    )
    two = tmp_path / "np2"
    tiny_sweep(two, "--grid", "s=5", "--np", "2")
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
    tiny_sweep(out, "--grid", "s=5,10", "--engine", "reference", "--workers", "2")
    check_tables(out, ["s"], {"h": "2"})
