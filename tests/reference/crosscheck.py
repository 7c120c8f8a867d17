# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Shared pieces of the kernel-vs-LAMMPS cross-checks: the same scene state handed to both
engines through a LAMMPS data file, and readers for their force and trajectory outputs."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

from analysis import engines
from analysis.lammps_files import read_dump
from analysis.scene import DECK_HEAD

LAMMPS_HEAD = DECK_HEAD

# builds the scene, runs it for whole cycles (base back at rest, grains in contact and moving),
# writes its state and the forces of that state (run 0: full-step velocities)
MAKE_STATE = LAMMPS_HEAD + """include ${inputs}/scene.lmp
include ${inputs}/dynamics.lmp
run $(v_warm_cycles*v_steps_per_cycle)
run 0
write_data state.data nocoeff
write_dump all custom forces.dump id fx fy tqz x y modify format float %.17g sort id
"""

# the same dynamics from the data file
FROM_STATE = LAMMPS_HEAD + """read_data ${data}
group grains type 1
group base type 2
pair_style gran/lj arms ${arms} overlap_limit ${overlap_limit} step_limit ${step_limit}
pair_coeff * * ${eps} ${gamma_n} ${gamma_s} ${mu}
timestep ${dt_used}
include ${inputs}/dynamics.lmp
"""

# its forces (possibly with other coefficients than the run that made the state)
FORCES_FROM_STATE = FROM_STATE + """run 0
write_dump all custom forces.dump id fx fy tqz modify format float %.17g sort id
"""

# the measured protocol (fix flow/strata, outputs into ${out}) from the data file
PROTOCOL_FROM_STATE = FROM_STATE + """include ${inputs}/measure.lmp
include ${inputs}/output.lmp
run ${nsteps}
"""

# its trajectory, a frame every step
TRAJECTORY_FROM_STATE = FROM_STATE + """dump traj grains custom 1 traj.dump id x y vx vy omegaz
dump_modify traj sort id format float %.17g
run ${nsteps_cc}
"""


def reference_exe():
    exe = engines.paths().get("reference")
    if not exe or not Path(exe).exists():
        pytest.skip("the reference kernel is not built")
    return exe


def run_reference(cwd, params, *args, timeout=3600):
    cmd = [reference_exe()] + [f"--{k}={v}" for k, v in params.items()] + list(args)
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError(f"sawtooth-ref failed ({proc.returncode}):\n{proc.stderr[-3000:]}")
    return proc


def read_table(path):
    """Whitespace table with a '#' header naming the columns (the kernel's outputs)."""
    lines = Path(path).read_text().splitlines()
    header = [l for l in lines if l.startswith("#")][-1].lstrip("#").split("(")[0].split()
    rows = np.array([[float(x) for x in l.split()] for l in lines if l and not l.startswith("#")])
    return header, rows


def read_lammps_trajectory(path):
    """Frames of a sorted custom dump -> {step: {column: array}}."""
    frames = {}
    for chunk in Path(path).read_text().split("ITEM: TIMESTEP\n")[1:]:
        lines = chunk.splitlines()
        cols = lines[7].split()[2:]
        rows = np.array([[float(x) for x in l.split()] for l in lines[8:]])
        frames[int(lines[0])] = dict(zip(cols, rows.T))
    return frames


__all__ = ["MAKE_STATE", "FORCES_FROM_STATE", "TRAJECTORY_FROM_STATE", "PROTOCOL_FROM_STATE", "read_dump", "run_reference", "read_table",
           "read_lammps_trajectory", "reference_exe"]
