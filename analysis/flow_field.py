# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The flow field of a run (field.json and field.npy, written alike by fix flow/field and by
sawtooth-ref --field yes): the per-block sums per bin of (phase, height, x across one tooth), and
the fields made from them (density, velocity, temperature) with errors from the block series
(analysis/uncertainty.py: reblocking of the block values); and, where the run measured them
(fix flow/field's forces, sawtooth-ref --field_forces yes), the levels' horizontal momentum
balance and the xy stress across the planes between levels, over the cycle and per phase."""

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from analysis import uncertainty

QUANTITIES = (
    "count",
    "sum_vx",
    "sum_vy",
    "sum_m",
    "sum_mvx",
    "sum_mvy",
    "sum_mv2",
    "sum_mvxvy",
)
FORCE_QUANTITIES = ("impulse_x", "base_impulse_x", "transfer_x")


@dataclass(frozen=True)
class Field:
    """A run's field: meta is field.json, sums the array of shape (block, quantity, phase, z,
    x) of field.npy; forces the array (block, quantity, phase, level) of the levels' balance
    sums (FORCE_QUANTITIES; the levels are the nz height bins and 'above'), or None."""

    meta: dict
    sums: np.ndarray
    forces: np.ndarray = None

    @classmethod
    def load(cls, path) -> "Field":
        """From field.json (or the run directory holding it) and the .npy it names."""
        path = Path(path)
        if path.is_dir():
            path = path / "field.json"
        meta = json.loads(path.read_text())
        sums = _described_array(path, meta["data"], QUANTITIES, "the data has", "quantities")
        forces = None
        if meta.get("forces"):
            forces = _described_array(
                path, meta["forces"], FORCE_QUANTITIES, "the forces have", "force quantities"
            )
        return cls(meta, sums, forces)

    def __getitem__(self, name) -> np.ndarray:
        """The per-block sums of one quantity, shape (block, phase, z, x)."""
        return self.sums[:, QUANTITIES.index(name)]

    @property
    def grid(self) -> dict:
        return self.meta["grid"]

    @property
    def blocks_done(self) -> int:
        return self.sums.shape[0]

    def z_centres(self) -> np.ndarray:
        g = self.grid
        return (np.arange(g["nz"]) + 0.5) * g["dz"]

    def x_centres(self) -> np.ndarray:
        g = self.grid
        return (np.arange(g["nx"]) + 0.5) * g["tooth_width"] / g["nx"]

    def phase_centres(self) -> np.ndarray:
        """Phase bin p holds the steps k of a cycle with floor(nphase (k mod N) / N) = p."""
        return (np.arange(self.grid["nphase"]) + 0.5) / self.grid["nphase"]

    def steps(self) -> np.ndarray:
        """Steps per block in each phase bin, shape (phase,)."""
        return self.meta["block_cycles"] * np.asarray(self.meta["phase_steps"], float)


def _described_array(path, entry, quantities, what, label) -> np.ndarray:
    """The .npy beside field.json (path) that its entry (file, quantities, shape) describes;
    ValueError if its quantities or its shape are not the description's."""
    array = np.load(path.parent / entry["file"])
    if tuple(entry["quantities"]) != quantities:
        raise ValueError(f"{path}: {label} {entry['quantities']}, not {quantities}")
    if list(array.shape) != list(entry["shape"]):
        raise ValueError(
            f"{path}: {what} shape {array.shape}, the description says "
            f"{entry['shape']} (a file of another write?)"
        )
    return array


def level_flows(field: Field) -> np.ndarray:
    """Per block and height bin, sum vx / count over x and phase, shape (block, z): with height
    cycle and the levels' y0 and dz, fix flow/strata's level velocities (nan for an empty bin)."""
    s = field["sum_vx"].sum(axis=(1, 3))
    c = field["count"].sum(axis=(1, 3))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(c > 0, s / np.where(c > 0, c, 1.0), np.nan)


def level_counts(field: Field) -> np.ndarray:
    """Mean grain number per block and height bin (fix flow/strata's Ncount), shape (block, z)."""
    steps = field.meta["block_cycles"] * field.meta["steps_per_cycle"]
    return field["count"].sum(axis=(1, 3)) / steps


def density(field: Field) -> np.ndarray:
    """Mean number of grains per unit area in each bin, per block: count / (steps of the bin's
    phase x bin area x teeth), shape (block, phase, z, x)."""
    g = field.grid
    teeth = field.meta["box_length"] / g["tooth_width"]
    area = g["tooth_width"] / g["nx"] * g["dz"] * teeth
    return field["count"] / (field.steps()[None, :, None, None] * area)


@dataclass(frozen=True)
class Mapped:
    """A field's mean per bin (phase, z, x) over the blocks, its error and whether the error is
    converged (uncertainty.Estimate.converged); nan where a bin held no grain."""

    mean: np.ndarray
    err: np.ndarray
    converged: np.ndarray


def _per_bin(field, estimate) -> Mapped:
    shape = field.sums.shape[2:]
    mean, err, conv = np.full(shape, np.nan), np.full(shape, np.nan), np.zeros(shape, bool)
    counts = field["count"]
    for idx in np.ndindex(*shape):
        c = counts[(slice(None),) + idx]
        if field.blocks_done < 2 or not c.sum() > 0:
            continue
        e = estimate((slice(None),) + idx)
        if e is not None:
            mean[idx], err[idx], conv[idx] = e.mean, e.error, e.converged
    return Mapped(mean, err, conv)


def velocity(field: Field, component="vx") -> Mapped:
    """The number-weighted mean velocity sum v / count per bin (the levels' convention) and its
    error: the delta-method error of the ratio of the block sums (uncertainty.ratio_error)."""
    s = field["sum_" + component]
    c = field["count"]
    return _per_bin(field, lambda i: uncertainty.ratio_error(s[i], c[i]))


def block_temperature(field: Field) -> np.ndarray:
    """Per block and bin, the kinetic temperature in the frame of the bin's centre of mass,
    T = (sum m v^2 - |sum m v|^2 / sum m) / (2 count) (two degrees of freedom), nan where empty."""
    m = field["sum_m"]
    with np.errstate(invalid="ignore", divide="ignore"):
        internal = field["sum_mv2"] - (field["sum_mvx"] ** 2 + field["sum_mvy"] ** 2) / m
        return np.where(field["count"] > 0, internal / (2.0 * field["count"]), np.nan)


def temperature(field: Field) -> Mapped:
    """The temperature per bin, mean of the block values (blocks in which the bin held grains)
    and its reblocked error (uncertainty.mean_error)."""
    t = block_temperature(field)

    def estimate(i):
        x = t[i][np.isfinite(t[i])]
        return uncertainty.mean_error(x) if x.size >= 2 else None

    return _per_bin(field, estimate)


def level_kinetic_stress(field: Field) -> np.ndarray:
    """Per block and height bin, the kinetic part of the xy stress over the whole width,
    -sum m (vx - Ux)(vy - Uy) / (samples x L dz) with U the bin's mass-weighted velocity over
    the block (x and phase summed), shape (block, z): the horizontal momentum carried across
    heights by streaming grains (the bins' volume average; the balance of the levels' momentum,
    plane_stress, counts the streaming as the transfers at the minima instead)."""
    s = {q: field[q].sum(axis=(1, 3)) for q in ("sum_m", "sum_mvx", "sum_mvy", "sum_mvxvy")}
    samples = field.meta["block_cycles"] * sum(field.meta["phase_steps"])
    area = field.meta["box_length"] * field.grid["dz"]
    with np.errstate(invalid="ignore", divide="ignore"):
        flux = s["sum_mvxvy"] - s["sum_mvx"] * s["sum_mvy"] / s["sum_m"]
        return np.where(s["sum_m"] > 0, -flux / (samples * area), np.nan)


def _forces(field: Field) -> np.ndarray:
    if field.forces is None:
        raise ValueError(
            "the run did not measure the forces (fix flow/field keyword forces, "
            "sawtooth-ref --field_forces yes)"
        )
    return field.forces


def level_balance(field: Field) -> dict:
    """Per block and level (the nz height bins, then 'above'), the mean horizontal force on the
    level's grains, shape (block, nz + 1) each: `contact` from the grains of the other levels
    (all forces less the base's: contacts within a level cancel), `base` of the base's contacts,
    `transfer` the momentum its grains bring in (less that they take out) when the levels are
    reassigned at the base minima, per unit time. Their sum is the level's horizontal momentum's
    change per unit time: in a steady state it averages to zero."""
    forces = _forces(field)
    time = field.meta["block_cycles"] * field.meta["steps_per_cycle"] * field.meta["dt_used"]
    f = forces.sum(axis=2) / time
    impulse, base, transfer = (f[:, FORCE_QUANTITIES.index(q)] for q in FORCE_QUANTITIES)
    return dict(contact=impulse - base, base=base, transfer=transfer)


def plane_stress(field: Field) -> dict:
    """Per block, the xy stress across the plane below each level 1 .. nz (at height y0 + l dz),
    shape (block, nz) each: minus the upward flux of horizontal momentum per unit length, by the
    contacts of grains below with grains above (`contact`) and by grains changing sides at the
    reassignments (`transfer`); and the base's force on the levels above the plane per unit
    length (`base_above`). The contact between levels a < b is counted at every plane between
    them (the assignment of a contact to the planes its branch crosses, in levels). In a steady
    state contact + transfer averages to base_above."""
    b = level_balance(field)
    above = {k: np.cumsum(v[:, ::-1], axis=1)[:, ::-1][:, 1:] for k, v in b.items()}
    length = field.meta["box_length"]
    return dict(
        contact=-above["contact"] / length,
        transfer=-above["transfer"] / length,
        base_above=above["base"] / length,
    )


def phase_times(field: Field) -> np.ndarray:
    """Time per block in each phase bin, shape (phase,): of the steps k = 1 .. N of a cycle each
    counts dt to the phase bin of k mod N (the minimum's step N counts half to the cycle it ends
    and half to the one it opens, both in phase bin 0), so bin p holds the steps j = 0 .. N - 1
    with floor(nphase j / N) = p."""
    n, nphase = field.meta["steps_per_cycle"], field.grid["nphase"]
    steps = np.bincount(np.arange(n) * nphase // n, minlength=nphase)
    return field.meta["block_cycles"] * field.meta["dt_used"] * steps


def phase_plane_stress(field: Field) -> dict:
    """Per block and phase bin, the xy stress across the plane below each level 1 .. nz while
    the base is in that phase, shape (block, phase, nz): `contact` and `base_above` as in
    plane_stress, from the impulses of that phase bin per unit time spent in it; averaged over
    the phases with the weights of phase_times they are plane_stress's. The transfers happen at
    the base minima only (all in phase bin 0): an impulse at one instant, not a rate, so
    `transfer` is given once per plane, shape (block, nz), as its mean over the cycle (plane_
    stress's). Per phase, base_above - contact is the rate at which the levels above the plane
    gain horizontal momentum per unit length in that phase: in a steady state it averages to
    minus the transfer stress over the cycle, and it swings through the cycle as the layer
    lands and lifts off."""
    forces = _forces(field)
    f = forces / phase_times(field)[None, None, :, None]
    impulse, base = (f[:, FORCE_QUANTITIES.index(q)] for q in ("impulse_x", "base_impulse_x"))

    def above(v):
        return np.cumsum(v[..., ::-1], axis=-1)[..., ::-1][..., 1:]

    length = field.meta["box_length"]
    return dict(
        contact=-above(impulse - base) / length,
        base_above=above(base) / length,
        transfer=plane_stress(field)["transfer"],
    )


def block_mean(values: np.ndarray) -> Mapped:
    """Per element of values (block, ...), the mean over the blocks and its reblocked error
    (uncertainty.mean_error on the block values; nan from fewer than 2 blocks)."""
    shape = values.shape[1:]
    mean, err, conv = values.mean(axis=0), np.full(shape, np.nan), np.zeros(shape, bool)
    for idx in np.ndindex(*shape):
        x = values[(slice(None),) + idx]
        if x.size >= 2 and np.all(np.isfinite(x)):
            e = uncertainty.mean_error(x)
            err[idx], conv[idx] = e.error, e.converged
    return Mapped(mean, err, conv)


def summary_line(field: Field) -> str:
    """What the file holds, in one line."""
    g = field.grid
    return (
        f"{field.meta['engine']} field, {field.meta['status']}: {field.blocks_done} of "
        f"{field.meta['blocks']} blocks of {field.meta['block_cycles']} cycles; "
        f"{g['nx']} x {g['nz']} x {g['nphase']} bins (x, z, phase), w = {g['tooth_width']:g}, "
        f"dz = {g['dz']:g}, height {g['height']}; "
        f"{_fraction(field):.3g} of the grain-steps above the top bin"
    )


def _fraction(field: Field) -> float:
    total = float(np.sum(field.meta["total"]))
    return float(np.sum(field.meta["above"])) / total if total > 0 else math.nan
