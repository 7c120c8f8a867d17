# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""analysis/flow_field.py and analysis/field_plot.py on fields built by hand: the derived fields
against their definitions on grains of known velocities, the file's consistency checks, and the
pictures drawn."""

import json

import numpy as np
import pytest

from analysis import field_plot, flow_field

GRID = dict(nx=2, nz=3, nphase=2, tooth_width=2.0, xorigin=0.0, y0=0.0, dz=1.0)


def write_field(tmp_path, sums, **meta):
    """field.json and field.npy as the engines write them, for these per-block sums."""
    blocks = sums.shape[0]
    description = dict(
        engine="test",
        status="finished",
        finished=True,
        steps_per_cycle=4,
        box_length=8.0,
        grid=dict(GRID, height="moving", amplitude=1.0),
        every=1,
        phase_steps=[2, 2],
        block_cycles=1,
        blocks=blocks,
        blocks_done=blocks,
        data=dict(file="field.npy", shape=list(sums.shape), quantities=list(flow_field.QUANTITIES)),
        above=[0] * blocks,
        total=[1] * blocks,
    )
    description.update(meta)
    np.save(tmp_path / "field.npy", sums)
    (tmp_path / "field.json").write_text(json.dumps(description))
    return tmp_path / "field.json"


def grains_sums(blocks, grains):
    """Per-block sums of grains given as (block, phase, z, x, m, vx, vy) samples."""
    sums = np.zeros((blocks, 8, 2, 3, 2))
    for b, p, z, x, m, vx, vy in grains:
        values = (1, vx, vy, m, m * vx, m * vy, m * (vx**2 + vy**2), m * vx * vy)
        sums[b, :, p, z, x] += values
    return sums


# two grains in one bin, of masses 1 and 0.5, in both blocks, and one elsewhere
GRAINS = [
    (b, 0, 1, 0, m, vx, vy)
    for b in range(2)
    for m, vx, vy in ((1.0, 1.0 + b, 0.0), (0.5, -1.0, 2.0))
] + [(b, 1, 2, 1, 1.0, 0.5, 0.5) for b in range(2)]


def test_velocity_density_temperature_and_stress_follow_their_definitions(tmp_path):
    field = flow_field.Field.load(write_field(tmp_path, grains_sums(2, GRAINS)))
    v = flow_field.velocity(field)
    # number-weighted: block 0 (1 - 1)/2, block 1 (2 - 1)/2, the ratio of the sums 1/4
    assert v.mean[0, 1, 0] == pytest.approx(0.25)
    assert v.mean[1, 2, 1] == pytest.approx(0.5) and np.isnan(v.mean[0, 0, 0])
    # 2 grains per 2 samples of the phase, bin area 1 x 1, 4 teeth
    assert flow_field.density(field)[0, 0, 1, 0] == pytest.approx(2 / (2 * 1.0 * 4))
    # block 0: centre of mass velocity U = (1 - 0.5, 1)/1.5; T = sum m |v - U|^2 / (2 n)
    U = np.array([0.5, 1.0]) / 1.5
    expected = (
        np.sum((np.array([1.0, 0.0]) - U) ** 2) + 0.5 * np.sum((np.array([-1.0, 2.0]) - U) ** 2)
    ) / 4
    assert flow_field.block_temperature(field)[0, 0, 1, 0] == pytest.approx(expected)
    # the single grain: no spread, no temperature, no stress
    assert flow_field.block_temperature(field)[0, 1, 2, 1] == pytest.approx(0.0)
    # z bin 1, block 0: -sum m (vx - Ux)(vy - Uy) / (samples 4 x L dz 8)
    flux = (1.0 - U[0]) * (0.0 - U[1]) + 0.5 * (-1.0 - U[0]) * (2.0 - U[1])
    assert flow_field.level_kinetic_stress(field)[0, 1] == pytest.approx(-flux / 32)
    assert flow_field.level_kinetic_stress(field)[0, 2] == pytest.approx(0.0)
    assert flow_field.level_flows(field)[1, 1] == pytest.approx(0.5)


def test_a_description_of_another_shape_is_refused(tmp_path):
    path = write_field(
        tmp_path,
        grains_sums(2, GRAINS),
        data=dict(file="field.npy", shape=[3, 8, 2, 3, 2], quantities=list(flow_field.QUANTITIES)),
    )
    with pytest.raises(ValueError, match="the data has shape"):
        flow_field.Field.load(path)


def test_pictures_are_drawn(tmp_path):
    field = flow_field.Field.load(write_field(tmp_path, grains_sums(2, GRAINS)))
    maps = field_plot.field_maps(field, tmp_path / "maps.png", tooth_height=2.0, gentle=0.99)
    profiles = field_plot.profile_plot(field, tmp_path / "profiles.png", min_count=0.0)
    assert maps.stat().st_size > 1000 and profiles.stat().st_size > 1000
    other = flow_field.Field(dict(field.meta, engine="reference"), field.sums)
    both = field_plot.profile_plot(field, tmp_path / "both.png", min_count=0.0, beside=other)
    rows = field_plot.figures.read_table(both.with_suffix(".csv"))
    assert {r["engine"] for r in rows} == {"test", "reference"}


def test_the_balance_assigns_a_contact_to_every_plane_between_its_grains(tmp_path):
    """Two grains in contact, one in level 0, one in level 2 (of 3 and 'above'), the force F on
    the upper one, its reaction on the lower, and a base force B on the lower grain, over one
    block of 4 steps of dt = 0.5 (time 2): the contact crosses the planes below levels 1 and 2
    and no other, so its stress there is -F / L; the base's force on the levels above them is
    B's share above the plane, none; a transfer T from level 0 into 'above' crosses all
    three planes."""
    F, B, T, dt, time, L = 3.0, 0.7, 0.4, 0.5, 2.0, 8.0
    forces = np.zeros((1, 3, 2, 4))
    forces[0, 0, 0, 2] = F * time  # impulse_x on level 2: the contact
    forces[0, 0, 0, 0] = (B - F) * time  # on level 0: the reaction and the base
    forces[0, 1, 0, 0] = B * time  # base_impulse_x on level 0
    forces[0, 2, 0, 3], forces[0, 2, 0, 0] = T, -T  # transfer_x
    np.save(tmp_path / "field.forces.npy", forces)
    description = dict(
        file="field.forces.npy",
        fix="base",
        shape=[1, 3, 2, 4],
        axes=["block", "quantity", "phase", "level"],
        quantities=list(flow_field.FORCE_QUANTITIES),
    )
    path = write_field(tmp_path, grains_sums(1, GRAINS[:1]), forces=description, dt_used=dt)
    field = flow_field.Field.load(path)
    b = flow_field.level_balance(field)
    assert np.allclose(b["contact"], [[-F, 0, F, 0]])
    assert np.allclose(b["base"], [[B, 0, 0, 0]])
    assert np.allclose(b["transfer"], [[-T / time, 0, 0, T / time]])
    s = flow_field.plane_stress(field)
    assert np.allclose(s["contact"], [[-F / L, -F / L, 0.0]])
    assert np.allclose(s["transfer"], [[-T / time / L] * 3])
    assert np.allclose(s["base_above"], 0.0)
    # per phase: the 2 phase bins of the 4 steps of a cycle take dt x 2 = 1 each; all the
    # impulses fell in phase 0, so there the contact stress is twice the cycle's, in phase 1
    # none; the transfer is the cycle's
    assert np.allclose(flow_field.phase_times(field), [1.0, 1.0])
    per_phase = flow_field.phase_plane_stress(field)
    assert np.allclose(per_phase["contact"], [[[-2 * F / L, -2 * F / L, 0.0], [0.0, 0.0, 0.0]]])
    assert np.allclose(per_phase["contact"].mean(axis=1), s["contact"])
    assert np.allclose(per_phase["base_above"], 0.0)
    assert np.allclose(per_phase["transfer"], s["transfer"])
    assert field_plot.phase_stress_plot(field, tmp_path / "phases.png", min_count=0.0).exists()
    with pytest.raises(ValueError, match="did not measure the forces"):
        flow_field.level_balance(flow_field.Field.load(write_field(tmp_path, grains_sums(1, []))))
    with pytest.raises(ValueError, match="did not measure the forces"):
        flow_field.phase_plane_stress(
            flow_field.Field.load(write_field(tmp_path, grains_sums(1, [])))
        )


@pytest.mark.parametrize(
    "steps, nphase, expected",
    [(4, 2, [2, 2]), (5, 2, [3, 2]), (400, 8, [50] * 8), (10, 3, [4, 3, 3])],
)
def test_phase_times_count_the_steps_of_each_phase_bin(tmp_path, steps, nphase, expected):
    """Steps k = 1 .. N of a cycle go to phase bin floor(nphase (k mod N) / N), step N (half to
    each cycle it bounds) to bin 0: counted by hand."""
    meta = dict(steps_per_cycle=steps, block_cycles=3, dt_used=0.25)
    field = flow_field.Field(dict(meta, grid=dict(GRID, nphase=nphase)), np.zeros((1, 8)))
    by_hand = np.zeros(nphase)
    for k in range(1, steps + 1):
        by_hand[(k % steps) * nphase // steps] += 1
    assert np.array_equal(by_hand, expected)
    assert np.allclose(flow_field.phase_times(field), 3 * 0.25 * np.array(expected))
