# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The scaling model of bench/scaling_model.py against what a domain decomposition must do: the
grid LAMMPS's rule picks (worked by hand), the ghosts a column keeps whatever the ranks, the
limits of a free network and of a layer held by one row of ranks, latency terms that grow with
the latency, the measured inputs recovered from runs made up with known costs, and bad input
refused with a message."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from bench import scaling_model as sm

REPO = Path(__file__).resolve().parents[2]
FREE = sm.Network(0.0, math.inf, "free")


def scene(**kw):
    """A layer of 10 grains per unit width, all in the lowest fifth of the box."""
    values = dict(
        grains_per_width=10.0,
        disks_per_width=6.0,
        box_height=100.0,
        heights=tuple(i / 1000 * 0.2 for i in range(1000)),
        cutoff=1.5,
        steps_per_build=10.0,
        steps_per_cycle=400,
        grain_step=5e-8,
        ghost_step=1e-8,
        imbalance=0.0,
    )
    values.update(kw)
    return sm.Scene(**values)


def test_the_grid_is_the_smallest_perimeter():
    # 1440 x 124.78 on 32 ranks: 32x1 gives 45 + 124.78, 16x2 gives 90 + 62.39, 8x4 180 + 31.2
    assert sm.lammps_grid(32, 1440, 124.78) == (16, 2)
    assert sm.lammps_grid(2, 1440, 124.78) == (2, 1)
    # 90 wide and 124.78 high: two ranks split the height (45 + 124.78 > 90 + 62.39)
    assert sm.lammps_grid(2, 90, 124.78) == (1, 2)
    assert sm.lammps_grid(4, 10, 10) == (2, 2)
    assert sm.lammps_grid(7, 10, 10) == (1, 7)  # a prime: one row or one column, the first


def test_ghosts_reach_through_as_many_subdomains_as_the_cutoff_spans():
    assert sm.hops(1.72, 1.72) == 1
    assert sm.hops(1.41, 1.72) == 2
    assert sm.hops(0.35, 1.72) == 5
    assert sm.hops(720, 1.72) == 1


def test_a_column_keeps_two_cutoffs_of_ghosts_whatever_its_width():
    s = scene()
    for ranks in (1, 2, 16, 256):
        load = sm.rank_load(s, 10.0 * 1000, ranks, (ranks, 1))
        assert load["ghosts"] == pytest.approx(2 * 10.0 * 1.5)
        assert load["owned"] == pytest.approx(10.0 * 1000 / ranks)


def test_one_rank_pays_its_grains_and_its_periodic_images_only():
    s = scene()
    t = sm.step_time(s, 10000, 1, sm.NETWORKS["ethernet"])
    assert t["messages"] == 0 and t["reductions"] == 0
    assert t["total"] == pytest.approx(10000 * 5e-8 + 30 * 1e-8)


def test_a_free_network_and_no_ghost_work_scale_perfectly():
    s = scene(ghost_step=0.0)
    for ranks in (2, 64, 4096):
        assert sm.efficiency(s, 1e6, ranks, FREE) == pytest.approx(1.0)


def test_a_layer_in_one_row_of_ranks_leaves_the_others_idle():
    # every grain lies in the lowest fifth: on a 1 x 2 or 1 x 5 grid one rank holds them all
    s = scene(ghost_step=0.0)
    assert sm.efficiency(s, 1e5, 2, FREE, (1, 2)) == pytest.approx(1 / 2)
    assert sm.efficiency(s, 1e5, 5, FREE, (1, 5)) == pytest.approx(1 / 5)
    # with ten rows the grains fill two
    assert sm.efficiency(s, 1e5, 10, FREE, (1, 10)) == pytest.approx(2 / 10, rel=0.01)


def test_latency_costs_grow_with_the_latency_and_log_p():
    s = scene()
    slow, fast = sm.Network(2e-5, math.inf, "slow"), sm.Network(1e-5, math.inf, "fast")
    a, b = sm.step_time(s, 1e5, 64, slow), sm.step_time(s, 1e5, 64, fast)
    assert a["messages"] == pytest.approx(2 * b["messages"])
    assert a["reductions"] == pytest.approx(2 * b["reductions"])
    r8, r64 = (sm.step_time(s, 1e5, p, fast)["reductions"] for p in (8, 64))
    assert r64 == pytest.approx(2 * r8)  # log2 64 = 2 log2 8


def test_strong_scaling_falls_and_weak_scaling_stays_near_one():
    s = scene()
    net = sm.NETWORKS["infiniband"]
    strong = [r["efficiency"] for r in sm.strong_rows(s, 46080, net)]
    assert strong[0] == pytest.approx(1.0)
    assert all(a >= b for a, b in zip(strong, strong[1:]))
    assert strong[-1] < 0.1
    weak = [r["efficiency"] for r in sm.weak_rows(s, 20000, net)]
    assert min(weak) > 0.9
    assert 0 < sm.half_point(sm.strong_rows(s, 46080, net)) < 4096


def test_the_replicated_state_grows_with_the_whole_scene():
    s = scene()
    one = sm.replicated_bytes(s, 1000)
    assert sm.replicated_bytes(s, 4000) == pytest.approx(4 * one)
    # 1000 grains and 600 base disks: 68 bytes per atom, 36 more per disk
    assert one == pytest.approx(68 * 1600 + 36 * 600)


def made_up(kind, width, owned, ghosts, cpu, steps=1000, grid=None, atoms=None):
    return dict(
        kind=kind,
        width=width,
        ranks=len(owned),
        atoms=atoms or sum(owned),
        grid=list(grid or (len(owned), 1)),
        cutoff=1.7,
        ghosts=[ghosts, ghosts],
        owned=owned,
        heights=[i / 100 * 0.3 for i in range(100)],
        box=[width, 120.0],
        memory_mb=10.0,
        steps=steps,
        cpu=cpu,
        builds=100,
        sections=dict(Pair=70.0, Comm=1.0, Modify=25.0),
    )


def test_the_inputs_come_back_from_runs_with_known_costs():
    grain, ghost, steps = 6e-8, 2e-8, 1000
    n = 32.0
    one = made_up(
        "one rank", 1440, [46080], 110, steps * (46080 * grain + 110 * ghost), atoms=55000
    )
    deck = made_up("ghosts as deck", 90, [2880], 110, steps * (2880 * grain + 110 * ghost))
    wide = made_up("ghosts widened", 90, [2880], 2300, steps * (2880 * grain + 2300 * ghost))
    # two 1D set-ups whose busiest rank holds 2 % and 4 % more than the mean
    a = made_up("set-up", 1440, [10200, 9800], 110, 0.0, steps=0)
    b = made_up("set-up", 1440, [10400, 9600], 110, 0.0, steps=0)
    s = sm.scene_from(dict(points=[one, deck, wide, a, b]))
    assert s.grain_step == pytest.approx(grain)
    assert s.ghost_step == pytest.approx(ghost)
    assert s.grains_per_width == pytest.approx(n)
    assert s.disks_per_width == pytest.approx((55000 - 46080) / 1440)
    assert s.steps_per_build == pytest.approx(10.0)
    assert s.imbalance == pytest.approx(0.03 * math.sqrt(10000))


def script(*args, cwd=REPO):
    return subprocess.run(
        [sys.executable, str(REPO / "bench" / "scaling_model.py"), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
    )


@pytest.mark.parametrize(
    "args, said",
    [
        (["predict", "--from", "no/such.json"], "no such file"),
        (["predict", "--latency", "0"], "must be a positive number"),
        (["predict", "--bandwidth", "nan"], "must be a positive number"),
        (["predict", "--network", "pigeon"], "invalid choice"),
        (["measure", "--rounds", "0"], "at least 1"),
        (["measure", "--small", "90", "--wide-cutoff", "45"], "below half of --small"),
    ],
)
def test_bad_input_is_refused(args, said, tmp_path):
    res = script(*args, cwd=tmp_path)
    assert res.returncode != 0
    assert said in res.stderr
    assert not list(tmp_path.iterdir())


def test_predict_prints_from_a_measurement(tmp_path):
    grain, ghost, steps = 6e-8, 2e-8, 1000
    points = [
        made_up("one rank", 1440, [46080], 110, steps * (46080 * grain + 110 * ghost)),
        made_up("two ranks", 1440, [23100, 22980], 110, steps * 46080 * grain * 1.02),
        made_up("ghosts as deck", 90, [2880], 110, steps * (2880 * grain + 110 * ghost)),
        made_up("ghosts widened", 90, [2880], 2300, steps * (2880 * grain + 2300 * ghost)),
    ]
    source = tmp_path / "scaling.json"
    source.write_text(json.dumps(dict(points=points)))
    res = script("predict", "--from", str(source), "--network", "ethernet")
    assert res.returncode == 0, res.stderr
    assert "strong scaling: 46080 grains" in res.stdout
    assert "at least 50 % efficient up to P = " in res.stdout
    assert "weak scaling: 23040 grains per rank" in res.stdout


LOG = """  orthogonal box = (0.0000000 -0.83000000 -0.50000000) to (90.000000 123.94784 0.50000000)
  1 by 2 by 1 MPI processor grid
  3720 atoms
Per MPI rank memory allocation (min/avg/max) = 3.931 | 4.241 | 4.550 Mbytes
Loop time of 0.0242742 on 2 procs for 0 steps with 3720 atoms
Nlocal:        1860.00 ave        3720 max           0 min
Nghost:        54.5000 ave         109 max           0 min
Communication cutoff = 1.7223774930783415
"""
DUMP = """ITEM: TIMESTEP
0
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS pp ff pp
0 90
-0.83 123.94784
-0.5 0.5
ITEM: ATOMS proc y
0 11.6
0 -0.83
1 70.0
"""


def test_a_set_up_run_is_read_from_its_log_and_dump():
    p = sm.parse_run(LOG, DUMP)
    assert p["grid"] == [1, 2] and p["atoms"] == 3720
    assert p["cutoff"] == pytest.approx(1.7223774930783415)
    assert p["ghosts"] == [54.5, 109.0]
    assert p["owned"] == [2, 1]
    assert p["box"] == pytest.approx([90.0, 124.77784])
    assert p["heights"] == pytest.approx([0.0, 12.43 / 124.77784, 70.83 / 124.77784])
    assert p["memory_mb"] == pytest.approx(4.241)
    assert "steps" not in p
