# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Shared pieces of the kernel-vs-LAMMPS cross-checks: the same scene state handed to both
engines through a LAMMPS data file, and readers for their force and trajectory outputs."""

from pathlib import Path

import numpy as np
import pytest

from analysis import engines
from analysis.lammps_files import read_dump

LAMMPS_HEAD = engines.DECK_HEAD

# builds the scene, runs it for whole cycles (base back at rest, grains in contact and moving),
# writes its state, the forces of that state (run 0: full-step velocities) and the force of the
# grains on the base (fix base/contact's vector: the base disks carry no force in LAMMPS)
MAKE_STATE = (
    LAMMPS_HEAD
    + """include ${inputs}/scene.lmp
include ${inputs}/dynamics.lmp
run $(v_warm_cycles*v_steps_per_cycle)
run 0
write_data state.data nocoeff
write_dump all custom forces.dump id type fx fy tqz x y modify format float %.17g sort id
print "$(f_base_contact[1]:%.17g) $(f_base_contact[2]:%.17g)" file base_force.txt screen no
"""
)

# the same dynamics from the data file
FROM_STATE = (
    LAMMPS_HEAD
    + """read_data ${data}
group grains type 1
group base type 2
pair_style gran/lj arms ${arms} overlap_limit ${overlap_limit} step_limit ${step_limit}
pair_coeff * * ${eps} ${gamma_n} ${gamma_s} ${mu}
timestep ${dt_used}
include ${inputs}/dynamics.lmp
"""
)

# its forces (possibly with other coefficients than the run that made the state)
FORCES_FROM_STATE = (
    FROM_STATE
    + """run 0
write_dump all custom forces.dump id type fx fy tqz modify format float %.17g sort id
print "$(f_base_contact[1]:%.17g) $(f_base_contact[2]:%.17g)" file base_force.txt screen no
"""
)

# the measured protocol (fix flow/strata, outputs into ${out}) from the data file
PROTOCOL_FROM_STATE = (
    FROM_STATE
    + """include ${inputs}/measure.lmp
include ${inputs}/output.lmp
run ${nsteps}
"""
)

# its trajectory, a frame every step
TRAJECTORY_FROM_STATE = (
    FROM_STATE
    + """dump traj grains custom 1 traj.dump id x y vx vy omegaz
dump_modify traj sort id format float %.17g
run ${nsteps_cc}
"""
)


def kernel():
    """The reference kernel (the test is skipped where it is not built)."""
    eng = engines.get("reference")
    if eng.missing():
        pytest.skip(eng.missing())
    return eng


def run_reference(cwd, params, *args, timeout=3600):
    """sawtooth-ref with the parameters as options and further arguments (--from_data=...) in
    cwd; RuntimeError with its output unless it finished."""
    options = [f"--{k}={v}" for k, v in params.items()]
    return kernel().run([*options, *args], cwd, timeout).check()


def read_kernel_table(path, rename=None):
    """A whitespace table of the kernel with a '# name name ... (note)' header, sorted by id."""
    lines = Path(path).read_text().splitlines()
    names = [l for l in lines if l.startswith("#")][-1].lstrip("#").split("(")[0].split()
    names = [(rename or {}).get(n, n) for n in names]
    rows = np.loadtxt(path, comments="#", ndmin=2)
    rows = rows[np.argsort(rows[:, names.index("id")])]
    return {n: rows[:, k] for k, n in enumerate(names)}


__all__ = [
    "MAKE_STATE",
    "FORCES_FROM_STATE",
    "TRAJECTORY_FROM_STATE",
    "PROTOCOL_FROM_STATE",
    "read_dump",
    "run_reference",
    "read_kernel_table",
    "kernel",
]
