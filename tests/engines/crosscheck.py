# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The decks of the kernel-vs-LAMMPS cross-checks (test_cross_check.py): the same scene state
handed to both engines through a LAMMPS data file, its forces, trajectory and measured protocol;
and the kernel run on that state."""

import pytest

from analysis import engines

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
