# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""analysis/replicas.py: the replicas' directories, seeds and deck variables, their exclusive
claims, and points run on the kernel: a target-error point's replicas run side by side and end
through their control files (ended_by control) once the rule is met, its record holding what the
rule judged; a replica that fails fails its point; a point of one replica is the plain run; and
the same on a LAMMPS engine."""

import json
import time

import numpy as np
import pytest

from analysis import engines, parameters, precision, replicas, results, uncertainty

TINY = dict(f=1.0, width=20, h=2, cycles=4, equilibrate=2, blocks=2)


def kernel():
    k = engines.get("reference")
    if k.missing():
        pytest.skip(k.missing())
    return k


def values(**params):
    return {**parameters.defaults(), **params}


def run_point(engine, params, pdir, plan, **kw):
    point = replicas.PointRun(engine, params, pdir, plan, **kw)
    point.start()
    while not point.poll():
        time.sleep(0.05)
    return point


def test_a_plan_is_recorded_and_read_back():
    plain = replicas.Plan()
    assert plain.plain and plain.definition() == {} and plain.initial == 1
    assert replicas.Plan.from_definition({}) == plain
    three = replicas.Plan(replicas=3)
    assert replicas.Plan.from_definition(three.definition()) == three and three.initial == 3
    target = replicas.Plan(target=precision.Target(0.01, 0.02, 3000, 5, 12))
    assert replicas.Plan.from_definition(json.loads(json.dumps(target.definition()))) == target
    assert target.initial == 5


def test_a_target_run_is_capped_in_whole_blocks_after_the_protocols_discard():
    plan = replicas.Plan(target=precision.Target(0.01, max_cycles=1010))
    assert replicas.run_cycles(values(equilibrate=100), plan) == (1020, 46)  # 910 -> 46 x 20
    assert replicas.run_cycles(values(equilibrate=100, cycles=300, blocks=4), replicas.Plan()) == (
        300,
        4,
    )


def test_replica_k_gets_its_seed_its_directory_and_with_a_target_its_control_file(tmp_path):
    v = values(seed=77)
    plain = replicas.replica_params({"s": "10"}, v, tmp_path, 0, replicas.Plan(replicas=2))
    assert plain == {"s": "10"}  # replica 0 is the point's own run
    second = replicas.replica_params({"s": "10"}, v, tmp_path, 2, replicas.Plan(replicas=3))
    assert second == {"s": "10", "seed": precision.replica_seed(77, 2)}
    assert replicas.replica_dir(tmp_path, 2) == tmp_path / "replica2"
    plan = replicas.Plan(target=precision.Target(0.01, max_cycles=500))
    t = replicas.replica_params({}, v, tmp_path, 1, plan)
    assert t["control"] == str(tmp_path / "replica1" / "control")
    assert (t["cycles"], t["blocks"]) == replicas.run_cycles(v, plan)


def test_a_claim_is_taken_once(tmp_path):
    assert replicas.claim(tmp_path, 0, {"replica": 0}) and replicas.claim(
        tmp_path, 3, {"replica": 3}
    )
    assert not replicas.claim(tmp_path, 3, {"replica": 3, "owner": "another"})
    assert list(replicas.claims(tmp_path)) == [0, 3]
    replicas.release(tmp_path, 3)
    assert list(replicas.claims(tmp_path)) == [0]


def test_a_target_point_stops_its_replicas_through_their_control_files(tmp_path):
    target = precision.Target(0.03, max_cycles=2000)
    plan = replicas.Plan(target=target)
    point = run_point(kernel(), TINY, tmp_path, plan)
    rec = point.result()
    decision = json.loads((tmp_path / "decision.json").read_text())
    assert decision["action"] == "stop" and rec["stopped_by"] == "target"
    # 4 to start with; the rule may add some, judging the lengths reached when it looks
    n = rec["replicas"]
    assert n >= 4 and rec["error_from"] == "replicas"
    assert rec["converged"] and rec["err"] <= 0.03 and rec["flag"] == ""
    seeds = [precision.replica_seed(parameters.defaults()["seed"], k) for k in range(n)]
    assert [r["seed"] for r in rec["runs"]] == seeds
    summaries = [results.Summary.load(replicas.replica_dir(tmp_path, k)) for k in range(n)]
    for k, s in enumerate(summaries):
        assert s.ended_by == "control" and s.finished, k
        assert s.parameters["seed"] == seeds[k]
        # the rule judged at least the minimum length, at most the cycles run
        judged = decision["lengths"][str(k)]
        assert target.min_cycles(2) <= judged <= s.cycles_done < s.data["cycles"]
    assert rec["cycles_used"] == sum(s.cycles_done for s in summaries)
    # the record's value is the replicas' series up to the lengths the rule judged, combined
    heads = [
        precision.run_estimate(replicas.series_of(s).head(decision["lengths"][str(k)]), 2)
        for k, s in enumerate(summaries)
    ]
    assert rec["flow"] == precision.combine(heads).overall.value


def test_a_replica_that_fails_fails_its_point(tmp_path):
    point = run_point(kernel(), dict(TINY, dt=0.5), tmp_path, replicas.Plan(replicas=2))
    with pytest.raises(replicas.Failed) as e:
        point.result()
    assert e.value.ending.kind == "step_limit" and "exit status" in e.value.reason


def test_a_point_of_one_replica_is_the_plain_run(tmp_path):
    kernel().run_scene(dict(TINY, cycles=300, blocks=2), tmp_path / "plain").check()
    point = run_point(
        kernel(), dict(TINY, cycles=300, blocks=2), tmp_path / "point", replicas.Plan()
    )
    rec = point.result()
    a = results.Summary.load(tmp_path / "plain")
    b = results.Summary.load(tmp_path / "point")
    assert a.physics()["overall"] == b.physics()["overall"]
    assert (rec["block_flow"], rec["block_err"]) == a.flow
    series = a.series()
    flow = series["sum_vx"] / series["count"]
    est = uncertainty.settled_mean(flow, floor=2)
    assert (rec["flow"], rec["err"], rec["start"]) == (est.mean, est.error, est.start)
    assert (rec["error_from"], rec["replicas"], rec["stopped_by"]) == ("one run", 1, "cycles")
    assert rec["cycles_needed"] == pytest.approx(
        est.start + est.n * (est.error / precision.REFERENCE_ERROR) ** 2
    )
    levels = {l["level"]: l for l in rec["levels"]}
    for l in a.levels():
        assert (levels[l.level]["block_v"], levels[l.level]["block_err"]) == (l.v, l.err)
    assert np.isfinite([l["v"] for l in rec["levels"]]).all()


def test_a_target_point_on_a_lammps_engine(tmp_path):
    launcher = engines.get("launcher")
    # a cap far beyond the target's length: a tiny scene runs 2000 cycles in about a second, so a
    # replica could reach that cap before a busy machine lets the rule look
    plan = replicas.Plan(target=precision.Target(0.03, max_cycles=50000))
    rec = run_point(launcher, TINY, tmp_path, plan).result()
    # the rule judges the replicas at the lengths they have reached when it looks (a busy machine
    # moves them), so it may add replicas to the first 4; every one ends through its control file
    assert rec["stopped_by"] == "target" and rec["replicas"] >= 4 and rec["err"] <= 0.03
    for k in range(rec["replicas"]):
        assert results.Summary.load(replicas.replica_dir(tmp_path, k)).ended_by == "control", k
