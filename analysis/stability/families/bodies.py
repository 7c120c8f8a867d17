# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Isolated bodies from a data file, the runs of the impact and creep cases: a few grains (type 1)
and fixed base disks (type 2), no gravity, no base motion (inputs/stability/bodies.lmp, or
sawtooth-ref --from_data); each body pair sits on its own row of the box."""

from analysis import engines, parameters
from analysis.lammps_files import read_dump, read_sphere_data, write_sphere_data
from analysis.stability.families.base import DECKS, fresh

D_BASE = parameters.defaults()["base_d"]
ROW = 3.0  # vertical spacing of the pairs (interaction range is < 1.5)
BOX_X = 40.0
DECK = DECKS / "bodies.lmp"
KERNEL_STEPS_PER_CYCLE = 1000  # the kernel's f is chosen so that its cycle rounding keeps dt


def run_bodies(engine, run_dir, dt, steps, atoms, box, coeffs, timeout):
    """Runs the bodies on an engines.Engine for steps at exactly dt with contact coefficients
    (gamma_n, gamma_s, mu). Returns the engines.Run and the final state (a frame, or None)."""
    run_dir = fresh(run_dir)
    write_sphere_data(run_dir / "bodies.data", box, atoms)
    gamma_n, gamma_s, mu = coeffs
    contact = dict(dt=repr(dt), gamma_n=gamma_n, gamma_s=gamma_s, mu=mu)
    if engine.is_lammps:
        run = engine.run_deck(
            DECK,
            run_dir,
            dict(contact, inputs=engines.INPUTS, out=run_dir.resolve(), run_steps=steps),
            timeout=timeout,
        )
        final = run_dir / "final.dump"
        state = read_dump(final) if run.returncode == 0 and final.exists() else None
    else:
        run = engine.run_scene(
            dict(
                contact,
                from_data=run_dir / "bodies.data",
                steps=steps,
                A=0.0,
                g=0.0,
                f=repr(1.0 / (KERNEL_STEPS_PER_CYCLE * dt)),
                write_data=run_dir / "final.data",
            ),
            run_dir,
            timeout=timeout,
        )
        final = run_dir / "final.data"
        state = read_sphere_data(final) if run.returncode == 0 and final.exists() else None
    return run, state
