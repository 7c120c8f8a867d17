# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The independent kernel (reference/) against the LAMMPS plugin: identical forces on an
identical state, trajectories that agree until chaos separates them (the divergence and its
growth rate are printed), and the same statistics on several scene points."""

import numpy as np
import pytest

from analysis import engines, parameters
from analysis.lammps_files import iter_dump_frames, read_dump
from analysis.results import Summary
from tests.engines.crosscheck import (
    FORCES_FROM_STATE,
    MAKE_STATE,
    PROTOCOL_FROM_STATE,
    TRAJECTORY_FROM_STATE,
    run_reference,
)
from tests.support.runs import read_kernel_table

SCENE = dict(f=0.5, s=10, h=4, warm_cycles=2)


@pytest.fixture(scope="module")
def state(tmp_path_factory):
    cwd = tmp_path_factory.mktemp("state")
    engines.run_lammps(MAKE_STATE, cwd, variables=SCENE).check()
    return cwd


@pytest.mark.parametrize("variant", [{}, {"gamma_s": 0.0}, {"arms": "radius"}])
def test_identical_state_gives_identical_forces(state, variant):
    params = {k: v for k, v in SCENE.items() if k != "warm_cycles"} | variant
    name = "_".join(variant) or "paper"
    where = state / f"lmp_{name}" if variant else state
    if variant:  # the LAMMPS forces of this variant, on the same state
        engines.run_lammps(
            FORCES_FROM_STATE, where, variables=params | {"data": state / "state.data"}
        ).check()
    lmp = read_dump(where / "forces.dump")
    on_base = np.loadtxt(where / "base_force.txt")
    run_reference(
        state,
        params,
        f"--from_data={state / 'state.data'}",
        "--steps=0",
        f"--dump_forces=ref_{name}.txt",
    )
    ref = read_kernel_table(state / f"ref_{name}.txt")
    assert np.array_equal(ref["id"], lmp["id"])
    # the grains' forces (the deck's fix base/contact leaves the base disks without forces:
    # fix vibrate ignores them)
    grains = lmp["type"] == 1
    in_contact = np.abs(lmp["tqz"][grains]) > 0
    gamma_s = variant.get("gamma_s", parameters.defaults()["gamma_s"])
    assert (in_contact.sum() > 100) == (gamma_s > 0)
    for a, b in (("fx", "fx"), ("fy", "fy"), ("tqz", "tz")):
        scale = np.abs(lmp[a][grains]).max() + 1e-300
        err = np.abs(lmp[a][grains] - ref[b][grains]).max() / scale
        print(f"{variant or 'paper'} {a}: max |LAMMPS - kernel| / max |LAMMPS| = {err:.2e}")
        assert err <= 1e-10
    # the force of the grains on the base: the sum of the kernel's reactions on its disks
    base = ~grains
    kernel_on_base = np.array([ref["fx"][base].sum(), ref["fy"][base].sum()])
    assert kernel_on_base[1] < 0  # the bed's weight
    scale = np.abs(ref["fy"][base]).max() * np.sqrt(base.sum())
    assert np.abs(on_base - kernel_on_base).max() <= 1e-10 * scale, (on_base, kernel_on_base)


def test_trajectories_agree_then_diverge_exponentially(state):
    steps = 400
    params = {k: v for k, v in SCENE.items() if k != "warm_cycles"}
    engines.run_lammps(
        TRAJECTORY_FROM_STATE,
        state / "lmp_traj",
        variables=params | {"data": state / "state.data", "nsteps_cc": steps},
    ).check()
    run_reference(
        state,
        params,
        f"--from_data={state / 'state.data'}",
        f"--steps={steps}",
        "--trajectory=ref_traj.txt",
        "--every=1",
    )
    lmp = dict(iter_dump_frames(state / "lmp_traj" / "traj.dump"))
    ref = read_kernel_table(state / "ref_traj.txt")
    width = parameters.defaults()["width"]
    divergence = []
    for step in range(1, steps + 1):
        at = ref["step"] == step  # the rows of one step, sorted by id
        frame = lmp[step]
        assert np.array_equal(frame["id"], ref["id"][at])
        dx = frame["x"] - ref["x"][at]
        dx -= width * np.round(dx / width)
        dy = frame["y"] - ref["y"][at]
        divergence.append(np.hypot(dx, dy).max())
    divergence = np.array(divergence)
    t = np.arange(1, steps + 1) * parameters.dt_used(params["f"], parameters.defaults()["dt"])
    grow = divergence > 1e-13
    rate = np.polyfit(t[grow], np.log(divergence[grow]), 1)[0] if grow.sum() > 10 else 0.0
    for k in (10, 50, 100, 200, 300, 400):
        print(f"step {k:4d}: max position difference {divergence[k - 1]:.3e}")
    print(
        f"exponential growth rate of the difference: {rate:.2f} per tau "
        f"(doubling time {np.log(2) / rate if rate > 0 else np.inf:.3f} tau)"
    )
    assert divergence[:100].max() < 1e-8, "the engines disagree within the first 100 steps"


# Fluidised points (Gamma = 2-4). Just above take-off (f = 0.4, Gamma = 1.26) the layer creeps:
# two runs of one engine from one state differ by 4 block errors at some levels (block errors
# there underestimate the true error), so such points do not test the engines.
POINTS = [dict(f=0.5, s=10, h=4), dict(f=0.7, s=20, h=4), dict(f=0.6, s=5, h=2)]


def compare_statistics(tmp_path, point, cycles, equilibrate):
    """Both engines measure the protocol from the same initial state (a LAMMPS data file): near
    the take-off threshold the layer keeps a memory of its initial packing far longer than a
    block, so different initial states differ by more than their block errors."""
    protocol = dict(cycles=cycles, equilibrate=equilibrate, blocks=10)
    lmp_dir, ref_dir = tmp_path / "lammps", tmp_path / "reference"
    engines.run_lammps(MAKE_STATE, tmp_path / "state", variables=point | {"warm_cycles": 0}).check()
    data = tmp_path / "state" / "state.data"
    engines.run_lammps(
        PROTOCOL_FROM_STATE, lmp_dir, variables=point | protocol | {"data": data, "out": lmp_dir}
    ).check()
    run_reference(tmp_path, point | protocol | {"out": ref_dir}, f"--from_data={data}")
    lmp, ref = Summary.load(lmp_dir), Summary.load(ref_dir)
    (v1, e1), (v2, e2) = lmp.flow, ref.flow
    combined = np.hypot(e1, e2)
    print(
        f"{point}: LAMMPS {v1:+.4f} +- {e1:.4f}, kernel {v2:+.4f} +- {e2:.4f}, "
        f"difference {(v1 - v2) / combined:+.2f} sigma"
    )
    deviations = []
    ref_levels = {round(l.z, 6): l for l in ref.levels(min_count=5)}
    for l in lmp.levels(min_count=5):
        other = ref_levels.get(round(l.z, 6))
        if other and l.err and other.err:
            deviations.append((l.v - other.v) / np.hypot(l.err, other.err))
    print(f"  levels: deviations in sigma {np.round(deviations, 2).tolist()}")
    return (v1 - v2) / combined, np.array(deviations)


@pytest.mark.parametrize("point", POINTS[:1], ids=["f0.5_s10_h4"])
def test_statistics_agree(tmp_path, point):
    overall, levels = compare_statistics(tmp_path, point, cycles=200, equilibrate=20)
    assert abs(overall) < 3.5
    assert len(levels) >= 4 and np.mean(np.abs(levels) < 3.5) >= 0.85


@pytest.mark.long
@pytest.mark.parametrize("point", POINTS, ids=["f0.5_s10_h4", "f0.7_s20_h4", "f0.6_s5_h2"])
def test_statistics_agree_long(tmp_path, point):
    overall, levels = compare_statistics(tmp_path, point, cycles=1000, equilibrate=100)
    assert abs(overall) < 3.0
    assert len(levels) >= 3 and np.mean(np.abs(levels) < 3.0) >= 0.9


# The paper's protocol (1000 cycles, 100 discarded, 10 blocks) on the f = 0.5 row of Fig. 2 (h = 4,
# every s of its full grid) and at h = 10, s = 40 (Fig. 3): six minutes on one core.
FIG2_ROW = [dict(f=0.5, s=s, h=4) for s in (5, 10, 15, 20, 25, 30, 35, 40, 45)]
FIG2_ROW.append(dict(f=0.5, s=40, h=10))
# collected over the parametrised runs: a test of the whole set after the last one
DEVIATIONS = {}


@pytest.mark.long
@pytest.mark.parametrize("point", FIG2_ROW, ids=[f"s{p['s']}_h{p['h']}" for p in FIG2_ROW])
def test_flow_agrees_on_fig2_row_long(tmp_path, point):
    """LAMMPS, with its fast contact loops, measures the kernel's physics: each point's overall
    flow within 3.5 combined errors (block errors understate the error where the layer keeps a
    memory of its packing, see POINTS)."""
    overall, _ = compare_statistics(tmp_path, point, cycles=1000, equilibrate=100)
    DEVIATIONS[(point["s"], point["h"])] = overall
    assert abs(overall) < 3.5


@pytest.mark.long
def test_fig2_row_deviations_are_errors_not_a_bias_long():
    """Over the points run above: the mean squared deviation is below 3 (1 if the block errors
    were exact; 3 has a chance of 1e-3 for ten honest points), and the deviations do not all
    have one sign, as a systematic difference between the engines would give."""
    if len(DEVIATIONS) < len(FIG2_ROW):
        pytest.skip("needs every point of test_flow_agrees_on_fig2_row_long in this session")
    z = np.array(list(DEVIATIONS.values()))
    print(f"deviations in sigma: {np.round(z, 2).tolist()}")
    assert np.mean(z**2) < 3.0
    assert 0 < np.sum(z > 0) < len(z)
