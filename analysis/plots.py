# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The pictures of single runs: velocity profiles v(z) of run summaries (Figs. 5, 6, the demo)
and a snapshot of a run's grains on its base with the level flows as arrows (Fig. 1, the demo),
as the rows and arrays figures.py draws; the base is drawn from its geometry and phase
(analysis/model.py), not read from the dump."""

import numpy as np

from analysis import figures, model, parameters
from analysis.lammps_files import read_dump_step

SNAPSHOT_MIN_COUNT = 0.5  # levels with fewer grains on average get no arrow
GRAIN_TYPE = 1
LEVEL_COLUMNS = ["z", "v", "err", "count", "blocks"]


def level_rows(summary, min_count, **fields) -> list:
    """One row per level of a run holding at least min_count grains on average: z, v, err,
    count, blocks (the run's blocks) and the given fields."""
    blocks = summary.data.get("blocks_done")
    return [
        {**fields, "z": l.z, "v": l.v, "err": l.err, "count": l.count, "blocks": blocks}
        for l in summary.levels(min_count=min_count)
    ]


def run_values(summary) -> dict:
    """Every deck variable of a run: its summary's parameters over the deck's defaults."""
    return {**parameters.defaults(), **summary.parameters}


def profile_plot(summaries, path, title="stratified flow v(z)", min_count=0.5):
    """v(z) of each run (one curve per s, one panel per f) with block standard errors, over the
    levels holding at least min_count grains on average."""
    rows = []
    for summary in summaries:
        p = run_values(summary)
        rows += level_rows(summary, min_count, f=float(p["f"]), s=float(p["s"]))
    return figures.save(figures.profiles_figure(rows, title), path)


def snapshot_grains(dump_path):
    """The grains of a run's last snapshot (x, y, radius arrays) and the phase of its base."""
    step, frame = read_dump_step(dump_path)
    grains = frame["type"] == GRAIN_TYPE
    return {k: frame[k][grains] for k in ("x", "y", "radius")}, step


def base_at(values: dict, phase: float) -> np.ndarray:
    """The base disk centres of a scene with the base at a phase of its cycle."""
    disks = model.base_disks(values)
    return disks + [0.0, model.base_height(phase, float(values["A"]))]


def snapshot_title(values, phase) -> str:
    return (
        f"s = {values['s']}, h = {values['h']}, f = {values['f']}/τ, the base at phase "
        f"{phase:.2f} of its cycle; arrows: the flow of each level"
    )


def snapshot_plot(dump_path, summary, path, x_range=(0.0, 30.0)):
    """Grains and base disks of a run's snapshot in a window, with one arrow per level (length ~
    its flow) and the arrows' key."""
    grains, step = snapshot_grains(dump_path)
    values = run_values(summary)
    phase = model.base_phase(step, int(summary.data["steps_per_cycle"]))
    fig = figures.snapshot_figure(
        level_rows(summary, SNAPSHOT_MIN_COUNT),
        grains,
        base_at(values, phase),
        float(values["base_d"]),
        snapshot_title(values, phase),
        x_range,
    )
    return figures.save(fig, path)
