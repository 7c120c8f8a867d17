# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Isolated bodies from a data file, the runs of the impact and creep cases: a few grains (type 1)
and fixed base disks (type 2), no gravity, no base motion (inputs/stability/bodies.lmp, or
sawtooth-ref --from_data); each body pair sits on its own row of the box."""

from analysis.lammps_files import write_sphere_data
from analysis.stability import launch
from analysis.stability.frames import read_data_atoms, read_frames

D_BASE = 0.33                 # base disk diameter
ROW = 3.0                     # vertical spacing of the pairs (interaction range is < 1.5)
BOX_X = 40.0
DECK = launch.DECKS / "bodies.lmp"


def run_bodies(engine, run_dir, dt, steps, atoms, box, coeffs, timeout):
    """Runs the bodies for steps at exactly dt with contact coefficients (gamma_n, gamma_s, mu).
    Returns the engine's result and the final state (a frame, or None)."""
    run_dir = launch.fresh(run_dir)
    write_sphere_data(run_dir / "bodies.data", box, atoms)
    gamma_n, gamma_s, mu = coeffs
    if engine == "reference":
        # A = 0, g = 0; f so that the kernel's rounding to whole cycles keeps dt exactly
        res = launch.run_kernel(dict(from_data=str(run_dir / "bodies.data"), steps=steps,
                                     dt=repr(dt), f=repr(1.0 / (1000.0 * dt)), A=0.0, g=0.0,
                                     gamma_n=gamma_n, gamma_s=gamma_s, mu=mu,
                                     write_data=str(run_dir / "final.data")),
                                run_dir, timeout)
        final = run_dir / "final.data"
        state = read_data_atoms(final) if res.returncode == 0 and final.exists() else None
    else:
        res = launch.run_deck(engine, DECK, run_dir,
                              dict(dt=repr(dt), run_steps=steps, gamma_n=gamma_n,
                                   gamma_s=gamma_s, mu=mu, out=str(run_dir.resolve())),
                              timeout)
        final = run_dir / "final.dump"
        state = read_frames(final)[-1][1] if res.returncode == 0 and final.exists() else None
    return res, state
