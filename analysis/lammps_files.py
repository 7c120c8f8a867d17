# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Readers and writers for LAMMPS text files used by the harness: data files, custom dumps (one
numpy reader, iter_dump_frames, under every dump function here) and thermo logs."""

from pathlib import Path

import numpy as np


def iter_dump_frames(path):
    """Every snapshot of a text 'dump custom' / write_dump file in order, as (timestep, columns):
    columns is a dict of column arrays sorted by id."""
    with open(path) as fh:
        lines = iter(fh)
        for line in lines:
            if not line.startswith("ITEM: TIMESTEP"):
                continue
            step = int(next(lines))
            next(lines)  # ITEM: NUMBER OF ATOMS
            natoms = int(next(lines))
            header = next(lines)
            while not header.startswith("ITEM: ATOMS"):  # the box bounds
                header = next(lines)
            names = header.split()[2:]
            body = " ".join(next(lines) for _ in range(natoms))
            rows = np.array(body.split(), dtype=float).reshape(natoms, len(names))
            if "id" in names:
                rows = rows[np.argsort(rows[:, names.index("id")])]
            yield step, {n: rows[:, k] for k, n in enumerate(names)}


def read_dump_frames(path):
    """Every snapshot of a dump whose atom count does not change, stacked: (steps, {column: array
    of shape (frames, atoms)}), atoms sorted by id."""
    steps, frames = [], []
    for step, columns in iter_dump_frames(path):
        steps.append(step)
        frames.append(columns)
    if not frames:
        raise ValueError(f"{path} holds no snapshot")
    if len({len(next(iter(f.values()))) for f in frames}) > 1:
        raise ValueError(f"{path}: the number of atoms changes between snapshots")
    return np.array(steps), {name: np.stack([f[name] for f in frames]) for name in frames[0]}


def read_dump_step(path):
    """Last snapshot of a text 'dump custom' / write_dump file, as (timestep, column arrays
    sorted by id)."""
    last = None
    for last in iter_dump_frames(path):
        pass
    if last is None:
        raise ValueError(f"{path} holds no snapshot")
    return last


def read_dump(path) -> dict:
    """Last snapshot of a text 'dump custom' / write_dump file, as column arrays sorted by id."""
    return read_dump_step(path)[1]


def read_sphere_data(path) -> dict:
    """Atoms (and Velocities) of a 2D LAMMPS data file, atom_style sphere, as one frame: id, type,
    radius, x, y, vx, vy, omegaz arrays sorted by id (velocities 0 where the file has none)."""
    lines = Path(path).read_text().splitlines()
    atoms, vel, section = {}, {}, None
    for raw in lines:
        line = raw.split("#")[0].strip()
        if not line:
            continue
        if line in ("Atoms", "Velocities"):
            section = line
            continue
        if line[0].isalpha():
            section = None
            continue
        w = line.split()
        if section == "Atoms" and len(w) >= 7:
            atoms[int(w[0])] = (int(w[1]), float(w[2]), float(w[4]), float(w[5]))
        elif section == "Velocities" and len(w) >= 7:
            vel[int(w[0])] = (float(w[1]), float(w[2]), float(w[6]))
    ids = np.array(sorted(atoms))
    out = {
        "id": ids.astype(float),
        "type": np.array([atoms[i][0] for i in ids], float),
        "radius": np.array([0.5 * atoms[i][1] for i in ids]),
        "x": np.array([atoms[i][2] for i in ids]),
        "y": np.array([atoms[i][3] for i in ids]),
    }
    out["vx"] = np.array([vel.get(i, (0.0, 0.0, 0.0))[0] for i in ids])
    out["vy"] = np.array([vel.get(i, (0.0, 0.0, 0.0))[1] for i in ids])
    out["omegaz"] = np.array([vel.get(i, (0.0, 0.0, 0.0))[2] for i in ids])
    return out


def write_sphere_data(path, box, atoms, ntypes=2, zbox=(-0.5, 0.5)):
    """Writes an atom_style sphere data file, 2D (z = 0) unless the atoms say otherwise.

    box = (xlo, xhi, ylo, yhi), zbox = (zlo, zhi); atoms = list of dicts with id, type,
    d (diameter), x, y and optional z, m (mass, default d^2 as in docs/model.md), vx, vy, vz,
    omega (about z, or a 3-vector)."""
    xlo, xhi, ylo, yhi = box
    zlo, zhi = zbox
    out = [
        f"sawtooth test configuration\n\n{len(atoms)} atoms\n{ntypes} atom types\n",
        f"{xlo!r} {xhi!r} xlo xhi\n{ylo!r} {yhi!r} ylo yhi\n{zlo!r} {zhi!r} zlo zhi\n\n"
        "Atoms # sphere\n\n",
    ]
    for a in atoms:
        d = a["d"]
        m = a.get("m", d * d)
        density = m / (4.0 / 3.0 * np.pi * (d / 2) ** 3)  # LAMMPS converts with the 3D volume
        z = float(a.get("z", 0.0))
        out.append(f"{a['id']} {a['type']} {d!r} {density!r} {a['x']!r} {a['y']!r} {z!r}\n")
    out.append("\nVelocities\n\n")
    for a in atoms:
        w = a.get("omega", 0.0)
        w = (0.0, 0.0, w) if np.ndim(w) == 0 else tuple(w)
        v = (a.get("vx", 0.0), a.get("vy", 0.0), a.get("vz", 0.0))
        out.append(f"{a['id']} " + " ".join(repr(float(c)) for c in (*v, *w)) + "\n")
    Path(path).write_text("".join(out))


def read_thermo(log_path, run=-1) -> dict:
    """The thermo table of one completed run of a LAMMPS log (the last by default), as {column:
    array} in the log's column order; read by lammps.formats.LogFile (python3-lammps)."""
    from lammps.formats import LogFile

    return {k: np.array(v) for k, v in LogFile(str(log_path)).runs[run].items()}
