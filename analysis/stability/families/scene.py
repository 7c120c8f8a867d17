# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Scene cases: the sawtooth scene itself (inputs/in.sawtooth, or sawtooth-ref), judged by how far
its grains drift after one base cycle from a baseline run at half the smallest dt."""

import math
from pathlib import Path

import numpy as np

from analysis import contact_physics as physics
from analysis import parameters
from analysis.kernel_files import read_kernel_frames
from analysis.lammps_files import iter_dump_frames
from analysis.stability.cases import WIDTH
from analysis.stability.families.base import Family, fresh
from analysis.stability.outcome import BASELINE, record_ending

MAX_SPEED = 1.0e3  # sigma/tau: a "finished" run with a faster grain is garbage
# Whole cycles are the only instants on a step at every dt; frame 1 is the end of the first
# cycle, the fall onto the rising base and the first impacts. Later cycles of the chaotic layer
# saturate the difference (0.2-0.6 sigma after two or three cycles at f = 1 and 1.5).
COMPARE_FRAME = 1
# the damping bound 2 m_eff / gamma_n with the round masses: a pair of grains, and a grain
# on a base disk
M_EFF_NOMINAL = {"pair": 0.45, "base": 0.8}


class WholeScene(Family):
    """A family that runs the scene's base and grains: the case's deck variables at width WIDTH,
    the step rounded as the deck does (a base cycle is whole steps)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.params = dict(width=WIDTH, **self.case.params)
        self.f = self.value("f")

    def value(self, name):
        """A deck variable of the case, or the deck's default."""
        return float(self.params.get(name, parameters.defaults()[name]))

    def dt_used(self, dt):
        return parameters.dt_used(self.f, dt)


class Scene(WholeScene):
    name = "scene"
    tolerance = 0.05
    measure = "rms grain position difference after one base cycle vs dt_ref = dt_min/2 [sigma]"

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.baseline_frames = None

    def prepare(self, case_dir, dts):
        dt_baseline = min(dts) / 2.0
        point, frames = self.run(dt_baseline, Path(case_dir) / BASELINE)
        point.role = BASELINE
        self.baseline_point = point
        if not point.stable:
            self.log(
                f"  {self.case.name}: baseline run at dt {dt_baseline:g} did not finish: "
                f"{point.message}"
            )
        self.baseline_frames = frames

    def run_point(self, dt, run_dir):
        point, frames = self.run(dt, run_dir)
        k = COMPARE_FRAME
        if (
            point.stable
            and self.baseline_frames is not None
            and k < len(frames)
            and k < len(self.baseline_frames)
        ):
            point.error, point.error2 = trajectory_difference(frames, self.baseline_frames, k)
        return point

    def run(self, dt, run_dir):
        """One scene run: cycles covering settings.scene_time, one block per cycle, positions at
        every whole cycle. Returns the point and its frames (None unless it is stable)."""
        n = parameters.steps_per_cycle(self.f, dt)
        cycles = max(1, int(math.ceil(self.settings.scene_time * self.f - 1e-9)))
        point = self.point(dt, run_dir)
        run_dir = fresh(run_dir)
        scene = dict(
            self.params, dt=repr(dt), cycles=cycles, equilibrate=0, blocks=cycles, strata="no"
        )
        if self.engine.is_lammps:
            extra = dict(dump_every=n, restart_every=1000)
        else:
            extra = dict(
                trajectory=str(run_dir / "trajectory.txt"),
                every=n,
                write_data=str(run_dir / "final.data"),
            )
        run = self.engine.run_scene(scene, run_dir, timeout=self.settings.timeout, extra=extra)
        record_ending(point, run)
        if not point.finished:
            return point, None
        try:
            frames = self.frames(run_dir)
        except Exception as e:  # noqa: BLE001
            point.diverged(f"no readable trajectory ({e})")
            return point, None
        why = check_finished_scene(frames, run, cycles * n)
        if why:
            point.diverged(why)
            return point, None
        return point, frames

    def frames(self, run_dir):
        if self.engine.is_lammps:
            return list(iter_dump_frames(run_dir / "trajectory.dump"))
        return read_kernel_frames(run_dir / "trajectory.txt", run_dir / "final.data")

    def predictions(self):
        gamma_n = self.value("gamma_n")
        out = {
            "two_body_pair": 2.0 * M_EFF_NOMINAL["pair"] / gamma_n,
            "two_body_base": 2.0 * M_EFF_NOMINAL["base"] / gamma_n,
        }
        if self.baseline_frames:
            limits = []
            for step, fr in self.baseline_frames:
                lam_d, lam_k = physics.network_rates(fr, WIDTH, gamma_n)
                limits.append((physics.linear_limit(lam_d, lam_k), step, lam_d, lam_k))
            best = min(limits)
            out["network"] = best[0]
            out["network_step"] = best[1]
            out["network_lambda_D"] = best[2]
            out["network_lambda_K"] = best[3]
            out["network_initial"] = limits[0][0]
            out["network_max"] = max(limits)[0]
        return out


def check_finished_scene(frames, run, nsteps):
    """Why a run that exited 0 is not a valid result ('' if it is)."""
    try:
        summary = run.summary()
    except ValueError as e:
        return f"exit 0 but {e}"
    why = "summary.json missing" if summary is None else summary.incomplete_reason()
    if why:
        return f"exit 0 but {why}"
    if not frames or frames[-1][0] != nsteps:
        return f"exit 0 but the trajectory ends at step {frames[-1][0] if frames else None}"
    n0 = int(np.sum(frames[0][1]["type"] == 1))
    for step, fr in frames:
        g = fr["type"] == 1
        if int(g.sum()) != n0:
            return f"exit 0 but {n0 - int(g.sum())} grains missing at step {step}"
        vals = np.concatenate([fr[k][g] for k in ("x", "y", "vx", "vy")])
        if not np.all(np.isfinite(vals)):
            return f"exit 0 but non-finite positions/velocities at step {step}"
        vmax = float(np.max(np.hypot(fr["vx"][g], fr["vy"][g]))) if g.any() else 0.0
        if vmax > MAX_SPEED:
            return f"exit 0 but a grain moves at {vmax:.3g} sigma/tau at step {step}"
    return ""


def trajectory_difference(frames, baseline_frames, k, width=WIDTH):
    """(rms position difference, rms velocity difference) of the grains at frame k."""
    a, b = frames[k][1], baseline_frames[k][1]
    ga, gb = a["type"] == 1, b["type"] == 1
    if not np.array_equal(a["id"][ga], b["id"][gb]):
        raise ValueError("different grains in the two runs")
    dx = a["x"][ga] - b["x"][gb]
    dx -= width * np.round(dx / width)
    dy = a["y"][ga] - b["y"][gb]
    dv2 = (a["vx"][ga] - b["vx"][gb]) ** 2 + (a["vy"][ga] - b["vy"][gb]) ** 2
    return float(np.sqrt(np.mean(dx * dx + dy * dy))), float(np.sqrt(np.mean(dv2)))
