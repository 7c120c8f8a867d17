# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""fix vibrate: the base's prescribed motion x = x_rest + A(1 - cos 2 pi f t) with its exact
velocity. Checked against the analytic law, against the stock 'fix move variable' path it
replaces (same scene, same forces to round-off), across a restart (exact) and a mid-run start
(no jump), and for its argument errors."""

import math
import shutil

import numpy as np
import pytest

from analysis.lammps_files import read_dump
from analysis import engines
from analysis.engines import DECK_HEAD, SCENE_DECK as DECK
from analysis.results import Summary
from analysis.lammps_files import read_dump_frames

# the small scene of the deck (s = 10, h = 2, width 30): base + grains + gran/lj, not yet moving
SCENE = DECK_HEAD + "include ${inputs}/scene.lmp\n"
VARS = dict(s=10, h=2, width=30, cycles=1, equilibrate=0, blocks=1, out=".")

# the stock path the deck used before fix vibrate: two equal-style formulas every step
FIX_MOVE = """variable zero equal 0.0
variable base_dy equal ${A}*(1-cos(2*PI*step/${steps_per_cycle}))
variable base_vy equal ${A}*2*PI*${f}*sin(2*PI*step/${steps_per_cycle})
fix base_motion base move variable v_zero v_base_dy NULL v_zero v_base_vy NULL
"""
VIBRATE = "fix base_motion base vibrate ${A} ${f}\n"
REST = """neighbor ${skin} bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
fix integrate grains nve/sphere disc
fix gravity grains gravity ${g} vector 0 -1 0
fix two_d all enforce2d
"""
ALL_DUMP = (
    "write_dump all custom state.dump id type x y vx vy omegaz fx fy tqz "
    "modify sort id format float %.17g\n"
)
BASE_DUMP = (
    "dump b base custom {every} base.dump id y vx vy\ndump_modify b sort id format float %.17g\n"
)


def run(lammps, name, motion, body, **extra):
    return lammps(SCENE + motion + REST + body, name=name, variables={**VARS, **extra}).check()


@pytest.mark.parametrize("steps", [1, 400])
def test_same_state_as_fix_move_to_round_off(lammps, tmp_path, steps):
    """From the same initial scene, after 1 step and after one base cycle (the grains hit the
    base), positions, velocities, forces and torques agree with the fix move path to round-off
    (the two differ only in rounding of the phase, 2 pi f t against 2 pi step / N)."""
    body = f"run {steps}\n" + ALL_DUMP
    run(lammps, "move", FIX_MOVE, body)
    run(lammps, "vibrate", VIBRATE, body)
    a, b = read_dump(tmp_path / "move" / "state.dump"), read_dump(
        tmp_path / "vibrate" / "state.dump"
    )
    assert np.array_equal(a["id"], b["id"])
    grains = a["type"] == 1
    # the grains have met the base by then: the comparison covers grain-base contacts
    assert steps == 1 or np.abs(a["fy"][grains]).max() > 1.0
    for k in ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz"):
        scale = max(np.abs(a[k]).max(), 1.0)
        assert np.abs(a[k] - b[k]).max() <= 1e-12 * scale, k


def test_motion_follows_the_law(lammps, tmp_path):
    """A = 0.7, f = 0.3 with dt = 0.005 (not a whole number of steps per cycle): every base disk
    at every 7th step is at y_rest + A(1 - cos 2 pi f t), v_y = 2 pi f A sin 2 pi f t, v_x = 0."""
    A, f, dt = 0.7, 0.3, 0.005
    body = "timestep 0.005\n" + BASE_DUMP.format(every=7) + "run 700\n"
    run(lammps, "law", VIBRATE, body, A=A, f=f)
    steps, b = read_dump_frames(tmp_path / "law" / "base.dump")
    t = steps * dt
    rest = b["y"][0]
    disp = b["y"] - rest[None]
    assert np.abs(disp - (A * (1 - np.cos(2 * math.pi * f * t)))[:, None]).max() < 1e-12
    assert (
        np.abs(b["vy"] - (2 * math.pi * f * A * np.sin(2 * math.pi * f * t))[:, None]).max() < 1e-12
    )
    assert not np.any(b["vx"])


def test_start_mid_run_has_no_jump(lammps, tmp_path):
    """Created at t0 != 0 the atoms are taken to be on their trajectory: the first step moves
    them by A[cos w t0 - cos w (t0 + dt)], not by the full offset A(1 - cos w t0)."""
    A, f, dt = 1.0, 0.5, 0.005
    body = (
        "run 100\nunfix base_motion\n"
        + ALL_DUMP.replace("state.dump", "before.dump")
        + "fix again base vibrate ${A} ${f}\nrun 1\n"
        + ALL_DUMP
    )
    run(lammps, "mid", VIBRATE, body)
    a = read_dump(tmp_path / "mid" / "before.dump")
    b = read_dump(tmp_path / "mid" / "state.dump")
    base = a["type"] == 2
    w = 2 * math.pi * f
    step = A * (math.cos(w * 100 * dt) - math.cos(w * 101 * dt))
    assert np.abs(b["y"][base] - a["y"][base] - step).max() < 1e-12
    assert np.abs(b["vy"][base] - A * w * math.sin(w * 101 * dt)).max() < 1e-12


def test_restart_continues_exactly(lammps, tmp_path):
    """The rest positions travel in the restart file: the base of a resumed run is bit-identical
    to the unsplit run's (its motion depends only on the rest positions and the step)."""
    dump = BASE_DUMP.format(every=50)
    run(lammps, "whole", VIBRATE, "run 300\nwrite_restart state.restart\n" + dump + "run 200\n")
    lammps(
        f"variable inputs index {DECK.parent}\ninclude {DECK.parent}/setup.lmp\nread_restart ../whole/state.restart\n"
        + (VIBRATE + REST)
        .replace("${A} ${f}", "1.0 0.5")
        .replace("${skin}", "0.6")
        .replace("${g}", "5.0")
        + dump
        + "run 200\n",
        name="resumed",
    ).check()
    _, a = read_dump_frames(tmp_path / "whole" / "base.dump")
    _, b = read_dump_frames(tmp_path / "resumed" / "base.dump")
    for k in ("y", "vx", "vy"):
        assert np.array_equal(a[k][1:], b[k][1:]), k


@pytest.mark.parametrize(
    "args, message",
    [
        ("-1 0.5", "fix vibrate: A = -1"),
        ("1 nan", "fix vibrate: f = nan"),
        ("1 0.5 axis x", "the x axis is periodic"),
        ("1 0.5 axis w", "axis = w is not allowed; it must be x, y or z"),
        ("1 0.5 axis z", "axis z in a 2D system"),
        ("1 0.5 phase 0", "unknown keyword phase"),
        ("1", "expected 'fix ID group vibrate A f [axis x|y|z]'"),
    ],
)
def test_bad_arguments(lammps, args, message):
    res = lammps(SCENE + f"fix v base vibrate {args}\n", name="bad", variables=VARS)
    assert res.returncode != 0
    assert message in res.output


# inputs/dynamics.lmp before fix vibrate and the neighbour tuning (the deck at commit 6f63693)
OLD_DYNAMICS = """neighbor ${skin} bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
variable zero equal 0.0
variable base_dy equal ${A}*(1-cos(2*PI*step/${steps_per_cycle}))
variable base_vy equal ${A}*2*PI*${f}*sin(2*PI*step/${steps_per_cycle})
fix base_motion base move variable v_zero v_base_dy NULL v_zero v_base_vy NULL
if "${rotation} == 1" then "fix integrate grains nve/sphere disc" &
   else "fix integrate grains nve"
fix gravity grains gravity ${g} vector 0 -1 0
fix two_d all enforce2d
"""
# the f = 0.5 row of Fig. 2 (h = 4, reduced grid and protocol) and the h = 10, s = 40 point
FLOW_POINTS = [(4, s) for s in (5, 10, 15, 20, 30, 40, 45)] + [(10, 40)]


@pytest.mark.long
def test_flow_agrees_with_the_old_deck(tmp_path):
    """The deck as it is now against the same deck with its old dynamics (fix move variable and
    the old neighbour settings): the chaotic trajectories part within a few cycles, so the two
    runs are independent samples of one physics, and their flows must agree within 3 combined
    block errors at every point (200 cycles, 40 discarded, 10 blocks)."""
    old_inputs = tmp_path / "old_inputs"
    shutil.copytree(DECK.parent, old_inputs)
    (old_inputs / "dynamics.lmp").write_text(OLD_DYNAMICS)
    protocol = dict(f=0.5, cycles=200, equilibrate=40, blocks=10, strata="no")
    rows = []
    for h, s in FLOW_POINTS:
        flows = []
        for name, inputs in (("new", DECK.parent), ("old", old_inputs)):
            out = tmp_path / f"h{h}-s{s}-{name}"
            engines.get("launcher").run_scene(
                dict(protocol, h=h, s=s), out, extra={"inputs": inputs}
            ).check()
            flows.append(Summary.load(out / "summary.json").flow)
        (v_new, e_new), (v_old, e_old) = flows
        rows.append(
            (h, s, v_new, e_new, v_old, e_old, abs(v_new - v_old) / math.hypot(e_new, e_old))
        )
    print("\n h  s   new flow        old flow        |diff| / combined error")
    for h, s, vn, en, vo, eo, z in rows:
        print(f"{h:2d} {s:2d}  {vn:+.4f} {en:.4f}  {vo:+.4f} {eo:.4f}  {z:.2f}")
    assert all(z < 3.0 for *_, z in rows), rows
