# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The pictures of single points: velocity profiles v(z) of their levels (Figs. 5, 6, the demo)
and a snapshot of a run's grains on its base with the level flows as arrows (Fig. 1, the demo),
as the rows and arrays figures.py draws; the base is drawn from its geometry and phase
(analysis/model.py), not read from the dump. The level flows are a point's honest ones
(analysis/replicas.py: its replicas' series), with what their errors are."""

import numpy as np

from analysis import figures, model, parameters
from analysis.lammps_files import read_dump_step

SNAPSHOT_MIN_COUNT = 0.5  # levels with fewer grains on average get no arrow
GRAIN_TYPE = 1
LEVEL_COLUMNS = ["z", "v", "err", "count", "blocks"]


def level_rows(record, min_count, **fields) -> list:
    """One row per level of a point's measured record (replicas.point_result) holding at least
    min_count grains on average: z, v, err, count, blocks (its first replica's blocks), its flag
    (the point's, and 'level not converged' where the level's error is a lower bound), where its
    error comes from, and the given fields."""
    rows = []
    for l in record["levels"]:
        if l.get("v") is None or not l["count"] > min_count or not l.get("blocks_used"):
            continue
        flag = [record.get("flag") or ""] + ([] if l.get("converged") else ["level not converged"])
        rows.append(
            {
                **fields,
                "z": l["z"],
                "v": l["v"],
                "err": l["err"],
                "count": l["count"],
                "blocks": record.get("blocks_done"),
                "flag": ", ".join(f for f in flag if f),
                "error_from": record.get("error_from", ""),
                "replicas": record.get("replicas"),
            }
        )
    return rows


def run_values(summary) -> dict:
    """Every deck variable of a run: its summary's parameters over the deck's defaults."""
    return {**parameters.defaults(), **summary.parameters}


def profile_plot(records, path, title="stratified flow v(z)", min_count=0.5):
    """v(z) of each point ((values, record) pairs: its deck variables and measured record; one
    curve per s, one panel per f) with its honest errors, over the levels holding at least
    min_count grains on average."""
    rows = []
    for values, record in records:
        rows += level_rows(record, min_count, f=float(values["f"]), s=float(values["s"]))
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


def snapshot_plot(dump_path, summary, record, path, x_range=(0.0, 30.0)):
    """Grains and base disks of a run's snapshot in a window, with one arrow per level of its
    point's measured record (length ~ its flow) and the arrows' key."""
    grains, step = snapshot_grains(dump_path)
    values = run_values(summary)
    phase = model.base_phase(step, int(summary.data["steps_per_cycle"]))
    fig = figures.snapshot_figure(
        level_rows(record, SNAPSHOT_MIN_COUNT),
        grains,
        base_at(values, phase),
        float(values["base_d"]),
        snapshot_title(values, phase),
        x_range,
    )
    return figures.save(fig, path)
