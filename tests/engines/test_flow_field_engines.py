# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The flow fields of the two engines (fix flow/field and sawtooth-ref --field yes) agree within
errors on a small point: per bin of (x across a tooth, height, phase) the mean vx and the grain
number, and the levels' momentum balance (fix flow/field forces, sawtooth-ref --field_forces
yes): the contact and transfer stresses across the planes between the levels and the base's
force on each level, with errors from independent replicas (seeds), the same seeds on both
engines."""

import numpy as np
import pytest

from analysis import flow_field
from tests.support import scene

POINT = dict(f=0.5, s=10, h=2, width=30, cycles=60, equilibrate=10, blocks=5)
SEEDS = (11, 22, 33, 44, 55, 66)
NX, NZ, NPHASE, EVERY = 2, 3, 2, 10
FIX = (
    f"fix field grains flow/field ${{steps_per_cycle}} 0.0 $(v_width/v_s) {NX} ${{dz}} {NZ} "
    f"{NPHASE} equilibrate ${{equilibrate}} cycles ${{cycles}} blocks ${{blocks}} every {EVERY} "
    "forces base_contact file ${out}/field.json\n"
)
KERNEL = [
    "--field=yes",
    f"--field_nx={NX}",
    f"--field_nz={NZ}",
    f"--field_nphase={NPHASE}",
    f"--field_every={EVERY}",
    "--field_forces=yes",
]
MIN_GRAINS = 1.0  # bins holding fewer grains on average are not compared


def replica_values(fields):
    """Per replica and bin: the run's mean vx (sum over blocks) and its mean grain number."""
    vx, n = [], []
    for f in fields:
        count = f["count"].sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            vx.append(f["sum_vx"].sum(axis=0) / count)
        n.append(count / (f.blocks_done * f.steps()[:, None, None]))
    return np.array(vx), np.array(n)


def mean_err(values):
    return values.mean(axis=0), values.std(axis=0, ddof=1) / np.sqrt(values.shape[0])


@pytest.fixture(scope="module")
def fields(tmp_path_factory):
    root = tmp_path_factory.mktemp("engines")
    out = {"lammps": [], "reference": []}
    for seed in SEEDS:
        lmp = root / f"lammps_{seed}"
        scene.run_scene(lmp, scene.deck_text(before_run=FIX), seed=seed, **POINT).check()
        out["lammps"].append(flow_field.Field.load(lmp))
        ref = root / f"reference_{seed}"
        scene.run_on("reference", ref, args=KERNEL, seed=seed, **POINT).check()
        out["reference"].append(flow_field.Field.load(ref))
    return out


def replica_balance(fields):
    """Per replica, the run's mean (over its blocks) contact and transfer stresses across the
    planes below levels 1 .. NZ and the base's force on each level 0 .. NZ - 1 per unit
    length, side by side in one vector."""
    out = []
    for f in fields:
        stress = flow_field.plane_stress(f)
        base = flow_field.level_balance(f)["base"][:, :NZ] / f.meta["box_length"]
        out.append(
            np.concatenate(
                [stress["contact"].mean(axis=0), stress["transfer"].mean(axis=0), base.mean(axis=0)]
            )
        )
    return np.array(out)


def balance_deviations(a, b):
    """The differences of the two replica sets' balance (replica_balance) in combined replica
    errors, and the larger of the two sets' mean magnitudes per entry."""
    (ma, ea), (mb, eb) = mean_err(replica_balance(a)), mean_err(replica_balance(b))
    return (ma - mb) / np.hypot(ea, eb), np.maximum(np.abs(ma), np.abs(mb))


def deviations(a, b):
    """Per occupied bin, the differences of the grain numbers and of the mean vx of two
    replica sets in combined replica errors; and the bins used."""
    (va, na), (vb, nb) = replica_values(a), replica_values(b)
    (ma, ea), (mb, eb) = mean_err(na), mean_err(nb)
    used = (ma >= MIN_GRAINS) & (mb >= MIN_GRAINS)
    (wa, fa), (wb, fb) = mean_err(va), mean_err(vb)
    z_count = (ma - mb)[used] / np.hypot(ea, eb)[used]
    z_v = (wa - wb)[used] / np.hypot(fa, fb)[used]
    return np.concatenate([z_count, z_v]), used


def test_fields_agree_within_replica_errors(fields):
    z, used = deviations(fields["lammps"], fields["reference"])
    assert used.sum() >= 8, "too few occupied bins: the point tests nothing"
    print(f"deviations in replica sigma: {np.round(z, 2).tolist()}")
    assert np.all(np.abs(z) < 5.0)
    assert np.mean(np.abs(z) < 3.0) >= 0.85


def test_the_comparison_can_fail(fields):
    """The field varies from bin to bin by many errors: a kernel field read with its phase
    bins swapped (the base's lowest and highest half-cycle) is told apart."""
    swapped = [flow_field.Field(f.meta, f.sums[:, :, ::-1]) for f in fields["reference"]]
    z, _ = deviations(fields["lammps"], swapped)
    assert np.abs(z).max() > 10


def test_balances_agree_within_replica_errors(fields):
    """The plane stresses and the base's forces per level of the two engines: their replica
    means differ by less than 4 combined replica errors everywhere and by less than 2.5 in
    most entries, the entries being large (the stresses at the lowest planes are of order 1)."""
    z, size = balance_deviations(fields["lammps"], fields["reference"])
    print(f"balance deviations in replica sigma: {np.round(z, 2).tolist()}")
    assert size.max() > 0.3, "the balance is too weak at this point to compare"
    assert np.all(np.isfinite(z)) and np.all(np.abs(z) < 4.0)
    assert np.mean(np.abs(z) < 2.5) >= 0.8


def test_the_balance_comparison_can_fail(fields):
    """A kernel balance with the base's impulse counted at the level above its grains' (the
    levels shifted by one) is told apart."""
    shifted = []
    for f in fields["reference"]:
        forces = f.forces.copy()
        forces[:, 1] = np.roll(forces[:, 1], 1, axis=-1)
        shifted.append(flow_field.Field(f.meta, f.sums, forces))
    z, _ = balance_deviations(fields["lammps"], shifted)
    assert np.abs(z).max() > 10
