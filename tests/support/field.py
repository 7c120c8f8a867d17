# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The flow field of docs/fix_flow_field.md redone from a trajectory of every step, for the
tests of both engines' fields."""

import math

import numpy as np

from analysis import flow_field


def bin_frames(
    frames, N, w, nx, dz, nz, nphase, equilibrate, cycles, blocks, every=1, amplitude=None
):
    """The field redone from a dump of every step (docs/fix_flow_field.md): for the steps
    k N + j, j = every, 2 every, .. N, of the measured cycles, the phase bin floor(nphase (j mod N)/N); the
    height bin floor(y/dz) at step k N (height cycle) or of y - A (1 - cos 2 pi j/N) at the
    step (moving), clamped below at 0, >= nz not binned; x bin floor(nx frac(x/w))."""
    steps, g = frames  # g: name -> array (step, grain), the grains in one order
    assert np.array_equal(steps, np.arange(cycles * N + 1)), "need every step from 0"
    per = (cycles - equilibrate) // blocks
    out = np.zeros((blocks, 8, nphase, nz, nx))
    for b in range(blocks):
        for k in range(equilibrate + b * per, equilibrate + (b + 1) * per):
            start = np.floor(g["y"][k * N] / dz)
            for j in range(every, N + 1, every):
                n = k * N + j
                x, y, vx, vy, m = (g[c][n] for c in ("x", "y", "vx", "vy", "mass"))
                if amplitude is None:
                    iz = start
                else:
                    iz = np.floor((y - amplitude * (1 - math.cos(2 * math.pi * j / N))) / dz)
                iz = np.maximum(iz, 0).astype(int)
                u = x / w
                ix = np.minimum(((u - np.floor(u)) * nx).astype(int), nx - 1)
                p = (j % N) * nphase // N
                sel = iz < nz
                values = (
                    np.ones_like(vx),
                    vx,
                    vy,
                    m,
                    m * vx,
                    m * vy,
                    m * (vx**2 + vy**2),
                    m * vx * vy,
                )
                for q, val in enumerate(values):
                    np.add.at(out[b, q, p], (iz[sel], ix[sel]), val[sel])
    return out


def balance_frames(frames, N, dt, dz, nz, nphase, equilibrate, cycles, blocks):
    """The levels' impulse and transfer sums of fix flow/field's forces redone from a dump of
    every step (docs/fix_flow_field.md), shape (block, 2, phase, nz + 1): the level of a grain in
    cycle k is floor(y/dz) at step k N (clamped below at 0, nz for the grains above); the steps
    k N + j, j = 0 .. N, add fx dt to its level in phase bin floor(nphase (j mod N)/N), the two
    minima (j = 0, N) fx dt/2 (velocity Verlet's trapezoid rule); at the
    minimum (k + 1) N that ends a measured cycle a grain changing level carries m vx (at that
    step) out of its old level into its new one, in phase bin 0."""
    steps, g = frames
    assert np.array_equal(steps, np.arange(cycles * N + 1)), "need every step from 0"
    per = (cycles - equilibrate) // blocks
    out = np.zeros((blocks, 2, nphase, nz + 1))

    def level(n):
        return np.clip(np.floor(g["y"][n] / dz), 0, nz).astype(int)

    for b in range(blocks):
        for k in range(equilibrate + b * per, equilibrate + (b + 1) * per):
            iz = level(k * N)
            for j in range(N + 1):
                w = dt / 2 if j in (0, N) else dt
                np.add.at(out[b, 0, (j % N) * nphase // N], iz, w * g["fx"][k * N + j])
            after = level((k + 1) * N)
            p = g["mass"][(k + 1) * N] * g["vx"][(k + 1) * N]
            moved = after != iz
            np.add.at(out[b, 1, 0], after[moved], p[moved])
            np.add.at(out[b, 1, 0], iz[moved], -p[moved])
    return out


def block_momentum_changes(frames, N, dz, nz, equilibrate, cycles, blocks):
    """Newton's second law's side of the balance, from a trajectory alone: per block (rows) and
    level (columns: nz, then the grains above), the change of the level's horizontal momentum
    sum m vx between the block's first and last base minimum, the levels assigned at each from
    y / dz (clamped at 0 and nz) as fix flow/field does."""
    per = (cycles - equilibrate) // blocks

    def momentum(cycle):
        n = cycle * N
        iz = np.clip(np.floor(frames["y"][n] / dz), 0, nz).astype(int)
        return np.bincount(iz, frames["mass"][n] * frames["vx"][n], minlength=nz + 1)

    starts = [equilibrate + b * per for b in range(blocks)]
    return np.array([momentum(s + per) - momentum(s) for s in starts])


def check_steady_balance(field, blocks):
    """A steady state's momentum balance as analysis.flow_field reads it: in every level holding
    grains the contact, base and transfer parts sum to zero within 3 block errors, and leaving
    out any one of them misses by more than 5; across every plane the contact and transfer
    stresses equal the base's force on the levels above, within 3 block errors, and the contacts
    and the base carry force (the check has teeth)."""
    parts = flow_field.level_balance(field)
    n = field.blocks_done
    assert n == blocks
    total = sum(parts.values())
    # the grains above the levels' grid: none in these scenes
    held = np.append(flow_field.level_counts(field).mean(axis=0) > 0.1, False)
    assert held.sum() >= 6

    def deviations(series):
        e = series.std(axis=0, ddof=1)[held] / np.sqrt(n)
        assert np.all(e > 0)
        return np.abs(series.mean(axis=0)[held]) / e

    assert deviations(total).max() < 3.0
    for part in parts:
        assert deviations(total - parts[part]).max() > 5.0, part
    stress = flow_field.plane_stress(field)
    gap = stress["contact"] + stress["transfer"] - stress["base_above"]
    assert np.all(np.abs(gap.mean(axis=0)) <= 3 * gap.std(axis=0, ddof=1) / np.sqrt(n) + 1e-12)
    assert np.abs(stress["contact"]).mean(axis=0).max() > 0.1
    assert np.abs(stress["base_above"].mean(axis=0)).max() > 0.1
