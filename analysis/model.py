# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The scene's rules of docs/model.md that the harness applies itself: where the base is in its
cycle, its disks on the sawtooth polyline (the pictures draw the rigid base from them instead of
reading it from a dump), and the level a grain holds for a cycle."""

import math

import numpy as np


def base_phase(step, steps_per_cycle):
    """Phase of the base in cycles, in [0, 1): 0 at the base minimum."""
    return (step % steps_per_cycle) / steps_per_cycle


def base_height(phase, amplitude):
    """y_base = A (1 - cos 2 pi phase) (docs/model.md)."""
    return amplitude * (1.0 - math.cos(2.0 * math.pi * phase))


def _intervals(length, spacing) -> float:
    """Each edge is cut into round(length/spacing) equal intervals, at least one (a float, so
    that a count too large to build stays a number: inf at worst)."""
    n = length / spacing
    return max(1.0, float(math.floor(n + 0.5)) if math.isfinite(n) else math.inf)


def base_edges(values: dict):
    """The profile's numbers (docs/model.md, inputs/parameters.lmp): tooth width w, the gentle
    edge's projected fraction and the intervals of the gentle and steep edges (a flat base: w is
    the width, one edge of round(width/spacing) intervals, none steep)."""
    width, spacing = float(values["width"]), float(values["base_spacing"])
    if values["base"] == "flat":
        return width, 1.0, _intervals(width, spacing), 0.0
    s, height = int(values["s"]), float(values["tooth_height"])
    gentle = 0.5 if values["base"] == "symmetric" else float(values["gentle"])
    w = width / s
    n_gentle = _intervals(math.hypot(gentle * w, height), spacing)
    n_steep = _intervals(math.hypot((1 - gentle) * w, height), spacing)
    return w, gentle, n_gentle, n_steep


def base_disk_count(values: dict) -> float:
    """The number of base disks the scene builds (inf where it is too large to count)."""
    w, _, n_gentle, n_steep = base_edges(values)
    return n_gentle if values["base"] == "flat" else float(values["s"]) * (n_gentle + n_steep)


def base_disks(values: dict) -> np.ndarray:
    """Centres (x, y) of the base disks at the base minimum, in the order the deck creates them:
    per tooth the valley and the gentle edge up to the peak, then the steep edge; mirrored
    (x -> L - x) with mirror yes; x in [0, L)."""
    width, height = float(values["width"]), float(values["tooth_height"])
    w, gentle, n_gentle, n_steep = base_edges(values)
    n_gentle, n_steep = int(n_gentle), int(n_steep)
    if values["base"] == "flat":
        x = np.arange(n_gentle) * width / n_gentle
        return np.c_[x, np.zeros(n_gentle)]
    m = np.arange(n_gentle + n_steep)
    up = m < n_gentle
    down = (m - n_gentle) / max(n_steep, 1)
    xt = np.where(up, m / n_gentle * gentle * w, gentle * w + down * (1 - gentle) * w)
    yt = np.where(up, m / n_gentle * height, height * (1 - down))
    tooth = np.arange(int(values["s"]))[:, None]
    x = (tooth * w + xt[None]).ravel()
    if values["mirror"] == "yes":
        x = width - x
    return np.c_[np.mod(x, width), np.tile(yt, int(values["s"]))]


def levels_at_minimum(y, y0, dz):
    """The level each grain holds for a cycle: floor((y - y0)/dz) at the base minimum, clamped
    below at 0 (the rule of fix flow/strata and docs/model.md)."""
    return np.maximum(np.floor((np.asarray(y) - y0) / dz), 0).astype(int)
