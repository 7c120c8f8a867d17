# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A grain resting on the vibrated base leaves it when the base accelerates downward faster
than gravity: at phase arccos(-1/Gamma)/(2 pi) of the cycle for a rigid contact, a little later
for our soft one; for Gamma < 1 it never leaves, hence no flow."""

import numpy as np
import pytest

from analysis import engines, parameters
from analysis.lammps_files import iter_dump_frames

CUT = 2.0 ** (1.0 / 6.0)


def contact_history(tmp_path, f, cycles):
    """Per step: does each grain touch the flat base row? A monolayer of grains of diameter 0.8
    on the unit grid: they do not touch each other (1 > 2^(1/6) 0.8), so each rests alone."""
    params = dict(
        f=f,
        s=1,
        h=1,
        width=12,
        base="flat",
        cycles=cycles,
        equilibrate=0,
        blocks=1,
        dmin=0.8,
        dmax=0.8,
        dump_every=1,
        dump_base="yes",
        strata="no",
    )
    out = tmp_path / f"f{f}"
    # the scene deck, with the grains starting at rest (no rolling over the bumps of the row)
    deck = engines.SCENE_DECK.read_text().replace(
        "include ${inputs}/output.lmp\n",
        "include ${inputs}/output.lmp\nvelocity grains set 0 0 0\n",
    )
    assert "velocity grains set 0 0 0" in deck
    engines.get("launcher").run_deck(
        deck, out, variables={"inputs": engines.INPUTS, "out": out, **params}
    ).check()
    steps, touching = [], []
    n = parameters.steps_per_cycle(f, parameters.defaults()["dt"])
    for step, d in iter_dump_frames(out / "trajectory.dump"):
        grain, base = d["type"] == 1, d["type"] == 2
        # grain-disk distances in the periodic x direction
        dx = d["x"][grain][:, None] - d["x"][base][None, :]
        dx -= 12.0 * np.round(dx / 12.0)
        dy = d["y"][grain][:, None] - d["y"][base][None, :]
        sigma = d["radius"][grain][:, None] + d["radius"][base][None, :]
        touching.append((np.hypot(dx, dy) < CUT * sigma).any(axis=1))
        steps.append(step)
    return np.array(steps), np.array(touching), n


@pytest.mark.parametrize("f", [0.38, 0.4])
def test_take_off_phase(tmp_path, f):
    d = parameters.defaults()
    gamma = d["A"] * (2 * np.pi * f) ** 2 / d["g"]
    predicted = np.arccos(-1.0 / gamma) / (2 * np.pi)
    steps, touching, n = contact_history(tmp_path, f, cycles=12)
    first = []
    for c in range(2, int(steps[-1] // n)):
        cycle = (steps > c * n) & (steps <= (c + 1) * n)
        phase = (steps[cycle] - c * n) / n
        for g in range(touching.shape[1]):
            t = touching[cycle, g]
            # only grains resting on the base at the start of the cycle take off "from rest"
            if not t[phase <= 0.15].all() or t.all():
                continue
            first.append(phase[np.argmin(t)])
    print(
        f"f={f} Gamma={gamma:.3f}: predicted take-off phase {predicted:.4f}, "
        f"measured {np.median(first):.4f} (min {min(first):.4f}, {len(first)} events)"
    )
    assert len(first) >= 10
    # soft contacts: the grain leaves a little after the rigid-contact phase, never before
    assert np.min(first) >= predicted - 1.0 / n
    assert 0.0 < np.median(first) - predicted < 0.03


def test_no_take_off_below_gamma_one(tmp_path):
    f = 0.3  # Gamma = 0.71
    steps, touching, n = contact_history(tmp_path, f, cycles=4)
    settled = steps > n
    assert touching[settled].all(), "a grain left the base although Gamma < 1"
