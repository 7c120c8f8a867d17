# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""How a scene run ended, as its summary says, on both engines alike: finished, with an id of
its own; stopped with the tag of the stop rule that fired (step_limit, which 0 switches off;
non_finite for a state that is not finite, before any other rule); incomplete when the deck ends
before the last block; never another run's summary left behind."""

import json

import pytest

from analysis import engines
from tests.support import hosts, scene
from tests.support.scene import ENGINES, TINY

# the default scene at f = 2.0, dt = 0.005: an impact no step of 0.005 resolves
UNSTABLE = dict(f=2.0, cycles=10, equilibrate=2, blocks=8)


@pytest.mark.parametrize("engine", ENGINES)
def test_unstable_run_stops_with_a_tag_and_says_so(engine, tmp_path):
    scene.needs(engine)
    stale = {
        "engine": "old",
        "status": "finished",
        "finished": True,
        "blocks_done": 8,
        "blocks": 8,
        "overall": {"v": 0.1, "err": 0.01, "block_values": []},
        "levels": [],
    }
    tmp_path.mkdir(exist_ok=True)
    (tmp_path / "summary.json").write_text(json.dumps(stale))
    res = scene.run_on(engine, tmp_path, **UNSTABLE)
    assert res.returncode != 0
    assert any(l.startswith("ERROR: [step_limit] ") for l in res.output.splitlines()), res.output[
        -2000:
    ]
    s = scene.summary(tmp_path / "summary.json")
    assert s["engine"] != "old" and s["status"] == "stopped" and s["finished"] is False
    assert s["stop"]["tag"] == "step_limit" and "step_limit" in s["stop"]["message"]
    assert s["blocks_done"] < s["blocks"] == 8


@pytest.mark.parametrize("engine", ENGINES)
def test_step_limit_zero_disables_the_stop(engine, tmp_path):
    res = scene.run_on(engine, tmp_path, **dict(UNSTABLE, cycles=6, blocks=4, step_limit=0))
    s = scene.summary(tmp_path / "summary.json")
    assert s["status"] != "running" and "[step_limit]" not in res.output
    assert s["stop"] is None or s["stop"]["tag"] != "step_limit", s["stop"]


@pytest.mark.parametrize("engine", ENGINES)
def test_finished_runs_have_their_own_id(engine, tmp_path):
    ids = []
    for k in range(2):
        scene.run_on(engine, tmp_path / str(k), **TINY).check()
        s = scene.summary(tmp_path / str(k) / "summary.json")
        assert s["status"] == "finished" and s["finished"] is True and s["stop"] is None
        assert s["cycles"] == TINY["cycles"] and s["blocks_done"] == TINY["blocks"]
        ids.append(s["run_id"])
    assert ids[0] != ids[1]


def test_deck_that_ends_before_the_last_block_says_incomplete(tmp_path):
    deck = scene.deck_text().replace(scene.RUN_LINE, "run $(3*v_steps_per_cycle)")
    (tmp_path / "in.deck").write_text(deck)
    v = {"inputs": str(scene.INPUTS), "out": str(tmp_path), **TINY}
    engines.run_lammps(tmp_path / "in.deck", tmp_path, variables=v).check()
    s = scene.summary(tmp_path / "summary.json")
    assert s["status"] == "stopped" and s["stop"]["tag"] == "incomplete"
    assert s["blocks_done"] == 1 and s["finished"] is False


# eps 1e308: the first contact's force overflows, and the state is infinite, then NaN
NON_FINITE = {
    # a grain that meets the base: the fix sees its infinite velocity at the end of that step
    "velocity": (dict(h=1, dmin=0.5, dmax=0.5), "fix flow/strata: atom "),
    # touching grains from the start: the pair style meets the NaN distance first
    "distance": (dict(h=2), "Pair gran/lj: atoms "),
}


@pytest.mark.parametrize("where", list(NON_FINITE))
@pytest.mark.parametrize("engine", hosts.MODES)
def test_a_state_that_is_not_finite_is_tagged_non_finite(engine, where, tmp_path):
    """Never overlap_limit (a NaN distance is no distance), lost_grains or LAMMPS's untagged
    'Non-numeric atom coords': the non_finite check comes first, during the equilibration too."""
    scene.needs(engine)
    extra, who = NON_FINITE[where]
    v = dict(TINY, equilibrate=3, cycles=5, blocks=2, eps=1e308, **extra)
    res = scene.run_scene(tmp_path, engine=engine, **v)
    assert res.returncode != 0 and res.ending.kind == "non_finite", res.output[-2000:]
    assert f"[non_finite] {who}" in res.ending.message, res.ending.message
    s = scene.summary(tmp_path)
    assert s["status"] == "stopped" and s["stop"]["tag"] == "non_finite"
