# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""results.Summary on real summaries of both engines: the overall flow is the mean of its block
values with the standard error of the mean (docs/model.md), the protocol is the one asked for, levels
are those that held grains, a stopped run says so, and an unreadable file is named."""

import json
import math

import numpy as np
import pytest

from analysis import engines, parameters, results

TINY = dict(s=10, h=2, width=20, cycles=6, equilibrate=2, blocks=4, f=0.3)


@pytest.fixture(scope="module", params=["launcher", "reference"])
def finished(request, tmp_path_factory):
    eng = engines.get(request.param)
    if eng.missing():
        pytest.skip(eng.missing())
    out = tmp_path_factory.mktemp(request.param)
    eng.run_scene(TINY, out).check()
    return results.Summary.load(out)


def test_flow_is_the_block_mean_with_its_standard_error(finished):
    values = np.array(finished.block_values)
    assert len(values) == TINY["blocks"] == finished.blocks_done == finished.blocks
    v, err = finished.flow
    assert v == pytest.approx(values.mean(), rel=1e-12, abs=1e-15)
    assert err == pytest.approx(values.std(ddof=1) / math.sqrt(len(values)), rel=1e-9)


def test_protocol_is_the_one_asked_for(finished):
    p = finished.protocol
    # f = 0.3, dt = 0.005: 1/(f dt) = 666.67 steps, rounded to 667; dt_used = 1/(0.3 * 667)
    assert p["steps_per_cycle"] == 667 and p["dt_used"] == 1.0 / (0.3 * 667)
    assert (p["f"], p["dt"]) == (0.3, parameters.defaults()["dt"])
    assert (p["cycles"], p["equilibrate"], p["blocks"]) == (6, 2, 4)
    assert p["block_cycles"] == (6 - 2) // 4
    assert finished.steps_done == 6 * 667 and finished.grains == 2 * 20
    assert finished.grain_steps == 40 * 6 * 667
    assert finished.finished and finished.stop is None and finished.run_id
    assert finished.incomplete_reason() is None


def test_levels_are_those_that_held_grains(finished):
    raw = finished.data["levels"]
    levels = finished.levels()
    assert [l.level for l in levels] == [
        l["level"] for l in raw if l["blocks_used"] > 0 and l["count"] > 0
    ]
    # the mean counts of all levels add up to the grains that were below the top level
    total = sum(l["count"] for l in raw)
    assert total == pytest.approx(finished.grains * (1 - finished.data["above_fraction"]))
    for m in sorted({l.count for l in levels}):
        assert finished.levels(min_count=m) == [l for l in levels if l.count > m]
    assert finished.levels(min_count=max(l.count for l in levels)) == []
    assert all(l.z == pytest.approx((l.level + 0.5) * finished.parameters["dz"]) for l in levels)


def test_cost_per_grain_step(finished):
    cost = finished.cost_per_grain_step
    if "wall_time" not in finished.data:
        assert cost is None
    else:
        assert cost == finished.data["wall_time"] / (40 * 6 * 667) and cost > 0
    assert finished.table().splitlines()[-1].startswith("overall flow v = ")


def test_the_table_shows_a_missing_error_as_such_never_as_nan(finished):
    """A level held in fewer than two blocks has no error (null in the summary): the table says
    so with '-' and a note, and prints no 'nan'."""
    data = json.loads(json.dumps(finished.data))
    occupied = [l for l in data["levels"] if l["blocks_used"]]
    occupied[-1]["err"] = None
    table = type(finished)(data=data, path=finished.path).table()
    assert "nan" not in table.lower()
    row = next(r for r in table.splitlines() if r.split()[:1] == [str(occupied[-1]["level"])])
    assert row.split()[-1] == "-"
    assert "fewer than two blocks" in table


def test_a_stopped_run(tmp_path):
    eng = engines.get("launcher")
    run = eng.run_scene(dict(overlap_limit=0.99, **TINY), tmp_path)
    s = run.summary()
    assert not s.finished and s.status == "stopped" and s.stop["tag"] == "overlap_limit"
    assert s.blocks_done < s.blocks
    assert s.incomplete_reason() == f"summary.json: {s.blocks_done} of {s.blocks} blocks done"


def test_a_summary_without_a_finite_flow_is_incomplete(finished, tmp_path):
    for v in (None, math.nan, "x"):
        data = {**finished.data, "overall": {**finished.data["overall"], "v": v}}
        assert results.Summary(data).incomplete_reason() == f"summary.json: flow is {v!r}"
    data = {k: x for k, x in finished.data.items() if k not in ("finished", "blocks_done")}
    assert results.Summary(data).incomplete_reason() == "summary.json lacks 'blocks_done'"


def test_how_it_ended_its_process_and_its_series(tmp_path):
    """The run contract's fields, on a LAMMPS run (the kernel's own tests cover its side):
    ended_by, cycles_done, the process, and the series the blocks are made of."""
    eng = engines.get("launcher")
    eng.run_scene(TINY, tmp_path).check()
    s = results.Summary.load(tmp_path)
    assert s.ended_by == "cycles" and s.cycles_done == TINY["cycles"]
    assert set(s.process) == {"host", "pid", "started", "updated"}
    series = s.series()
    assert list(series) == s.data["series"]["columns"]
    assert all(len(c) == TINY["cycles"] for c in series.values())
    per = (TINY["cycles"] - TINY["equilibrate"]) // TINY["blocks"]
    for b, value in enumerate(s.block_values):
        k = slice(TINY["equilibrate"] + b * per, TINY["equilibrate"] + (b + 1) * per)
        assert value == pytest.approx(series["sum_vx"][k].sum() / series["count"][k].sum())
    # no series named, or a file that is gone
    assert results.Summary({**s.data, "series": None}).series() is None
    (tmp_path / "series.npy").unlink()
    with pytest.raises(ValueError, match="series.npy: no readable series"):
        s.series()


def test_unreadable_summaries_are_named(tmp_path):
    with pytest.raises(ValueError, match=str(tmp_path / "summary.json")):
        results.Summary.load(tmp_path)
    (tmp_path / "summary.json").write_text('{"overall": ')
    with pytest.raises(ValueError, match="summary.json"):
        results.Summary.load(tmp_path / "summary.json")
    (tmp_path / "summary.json").write_text("[1, 2]")
    with pytest.raises(ValueError, match="not a summary"):
        results.Summary.load(tmp_path)
    (tmp_path / "summary.json").write_text(json.dumps({"blocks": 2}))
    with pytest.raises(KeyError, match="'overall'"):
        results.Summary.load(tmp_path).flow
