"""Readers and writers for LAMMPS text files used by the harness: data files and custom dumps."""

import numpy as np
from pathlib import Path


def read_dump(path) -> dict:
    """Last snapshot of a text 'dump custom' / write_dump file, as column arrays sorted by id."""
    lines = Path(path).read_text().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[start].split()[2:]
    rows = np.array([[float(x) for x in l.split()] for l in lines[start + 1:] if l.strip()])
    rows = rows[np.argsort(rows[:, names.index("id")])] if "id" in names else rows
    return {n: rows[:, k] for k, n in enumerate(names)}


def write_sphere_data(path, box, atoms, ntypes=2):
    """Writes a 2D atom_style sphere data file.

    box = (xlo, xhi, ylo, yhi); atoms = list of dicts with id, type, d (diameter), x, y and
    optional m (mass, default d^2 as in MODEL.md), vx, vy, omega."""
    xlo, xhi, ylo, yhi = box
    out = [f"sawtooth test configuration\n\n{len(atoms)} atoms\n{ntypes} atom types\n",
           f"{xlo!r} {xhi!r} xlo xhi\n{ylo!r} {yhi!r} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n"]
    for a in atoms:
        d = a["d"]
        m = a.get("m", d * d)
        density = m / (4.0 / 3.0 * np.pi * (d / 2) ** 3)    # LAMMPS converts with the 3D volume
        out.append(f"{a['id']} {a['type']} {d!r} {density!r} {a['x']!r} {a['y']!r} 0.0\n")
    out.append("\nVelocities\n\n")
    for a in atoms:
        out.append(f"{a['id']} {a.get('vx', 0.0)!r} {a.get('vy', 0.0)!r} 0.0 0.0 0.0 "
                   f"{a.get('omega', 0.0)!r}\n")
    Path(path).write_text("".join(out))
