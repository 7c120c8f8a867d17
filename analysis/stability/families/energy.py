# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Energy cases: the scene with every dissipative term off and the base at rest
(inputs/stability/energy.lmp, or sawtooth-ref), judged by how well velocity Verlet keeps the
energy, which it conserves up to O(dt^2) (a shadow Hamiltonian)."""

import numpy as np

from analysis import contact_physics as physics
from analysis import engines
from analysis.kernel_files import read_kernel_frames
from analysis.lammps_files import iter_dump_frames
from analysis.stability.cases import WIDTH
from analysis.stability.families.base import DECKS, fresh
from analysis.stability.families.scene import WholeScene
from analysis.stability.outcome import record_ending

SAMPLE = 0.04  # tau between energy samples (the largest ladder dt)
DECK = DECKS / "energy.lmp"


class Energy(WholeScene):
    name = "energy"
    tolerance = 1e-3
    measure = "rms |E(t) - E(0)| / <KE>, damping off"

    def run_point(self, dt, run_dir):
        """error: rms_t |E(t) - E(0)| / <KE>_t, fluctuation and drift; error2: the drift alone
        (slope of a linear fit times the run time) / <KE>."""
        p = self.params
        dt_used = self.dt_used(dt)
        steps = int(round(self.settings.energy_time / dt_used))
        every = max(1, int(round(SAMPLE / dt_used)))
        point = self.point(dt, run_dir)
        run_dir = fresh(run_dir)
        if self.engine.is_lammps:
            run = self.engine.run_deck(
                DECK,
                run_dir,
                dict(
                    p,
                    dt=repr(dt),
                    inputs=engines.INPUTS,
                    out=run_dir.resolve(),
                    sample_every=every,
                    run_steps=steps,
                ),
                timeout=self.settings.timeout,
            )
        else:
            run = self.engine.run_scene(
                dict(p, dt=repr(dt)),
                run_dir,
                extra=dict(
                    steps=steps,
                    every=every,
                    trajectory=run_dir / "trajectory.txt",
                    write_data=run_dir / "final.data",
                ),
                timeout=self.settings.timeout,
            )
        record_ending(point, run)
        if not point.finished:
            return point
        try:
            frames = (
                list(iter_dump_frames(run_dir / "energy.dump"))
                if self.engine.is_lammps
                else read_kernel_frames(run_dir / "trajectory.txt", run_dir / "final.data")
            )
        except Exception as e:  # noqa: BLE001
            point.diverged(f"no readable trajectory ({e})")
            return point
        g = self.value("g")
        e, ke = [], []
        for _, fr in frames:
            ei, ki = physics.total_energy(fr, WIDTH, g)
            e.append(ei)
            ke.append(ki)
        e, ke = np.array(e), np.array(ke)
        t = np.array([s for s, _ in frames]) * dt_used
        if len(frames) < 3 or frames[-1][0] != steps or not np.all(np.isfinite(e)):
            point.diverged("exit 0 but the energy series is incomplete or not finite")
            return point
        point.error = float(np.sqrt(np.mean((e - e[0]) ** 2)) / np.mean(ke))
        point.error2 = float(np.polyfit(t - t[0], e, 1)[0] * (t[-1] - t[0]) / np.mean(ke))
        if not point.error < 1.0:
            point.diverged(f"exit 0 but the energy changed by {point.error:.3g} x <KE>")
        return point
