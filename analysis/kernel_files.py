# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Readers of the kernel's own output files (sawtooth-ref --trajectory), as frames in the layout
of lammps_files: dicts of arrays sorted by id (id, type, radius, x, y, vx, vy, omegaz)."""

import numpy as np

from analysis.lammps_files import read_sphere_data


def read_kernel_frames(traj_path, data_path):
    """Frames of a sawtooth-ref --trajectory file (grains only: step id x y vx vy omega), with
    type and radius from its --write_data file; base disks are added at their data-file
    positions (the frames used here are taken at whole cycles, where the base is at rest
    position, or with A = 0). A list of (step, frame)."""
    data = read_sphere_data(data_path)
    by_id = {int(i): k for k, i in enumerate(data["id"])}
    rows = np.loadtxt(traj_path, ndmin=2)
    frames = []
    base = data["type"] == 2
    for step in np.unique(rows[:, 0]):
        r = rows[rows[:, 0] == step]
        r = r[np.argsort(r[:, 1])]
        k = np.array([by_id[int(i)] for i in r[:, 1]], int)
        fr = {
            "id": r[:, 1],
            "type": np.ones(len(r)),
            "radius": data["radius"][k],
            "x": r[:, 2],
            "y": r[:, 3],
            "vx": r[:, 4],
            "vy": r[:, 5],
            "omegaz": r[:, 6],
        }
        if base.any():
            for name in fr:
                src = {
                    "type": data["type"],
                    "radius": data["radius"],
                    "id": data["id"],
                    "x": data["x"],
                    "y": data["y"],
                }.get(name)
                extra = src[base] if src is not None else np.zeros(int(base.sum()))
                fr[name] = np.concatenate([fr[name], extra])
            order = np.argsort(fr["id"])
            fr = {n: a[order] for n, a in fr.items()}
        frames.append((int(step), fr))
    return frames
