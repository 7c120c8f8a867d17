# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The cases of the stability suite and its two settings (full and --quick): data only; what a
case family runs and measures is in families/."""

from dataclasses import dataclass, field

from analysis import parameters

LADDER = (0.00125, 0.0025, 0.005, 0.01, 0.02, 0.04)
FINE_LADDER = (0.0003125, 0.000625) + LADDER  # for the strongly damped cases
PAPER_WIDTH = parameters.defaults()["width"]  # L of the paper, over which s counts the teeth
WIDTH = 36.0  # scene width here; the tooth width 90/s is kept


@dataclass
class Settings:
    """What distinguishes --quick from the full suite."""

    scene_time: float = 4.0  # tau of the scene runs (whole cycles; at least one)
    energy_time: float = 4.0  # tau of the damping-off runs
    impact_phases: int = 8  # entry phases per impact speed
    creep_time: float = 2.0  # tau
    refine: int = 4  # bisection steps between largest stable and smallest unstable
    timeout: float = 900.0  # s per run


FULL = Settings()
QUICK = Settings(scene_time=2.0, energy_time=2.0, impact_phases=4, creep_time=2.0, refine=3)


@dataclass
class Case:
    name: str
    family: str  # a key of families.FAMILIES: scene | energy | impact | creep
    description: str
    params: dict = field(default_factory=dict)
    dts: tuple = LADDER


def _scene(name, description, dts=LADDER, s=20, **params):
    """A scene case; s is the paper's number of teeth over L = 90 (tooth width kept)."""
    teeth = s * WIDTH / PAPER_WIDTH
    if abs(teeth - round(teeth)) > 1e-9:
        raise ValueError(f"{name}: s = {s} does not give whole teeth at width {WIDTH}")
    return Case(name, "scene", description, dict(s=int(round(teeth)), **params), dts)


CASES = [
    _scene("paper", "paper scene: f 0.5, s 20, h 4, gamma_n = gamma_s = 5, mu 0.5"),
    _scene("f1.0", "high frequency f = 1.0 (Gamma 7.9)", f=1.0),
    _scene("f1.5", "high frequency f = 1.5 (Gamma 17.8)", f=1.5),
    _scene("h16", "thick layer h = 16", h=16),
    _scene("h32", "thick layer h = 32", h=32),
    _scene("s45", "narrow teeth s = 45 (w = 2)", s=45),
    _scene("gamma_s0", "no tangential force, gamma_s = 0", gamma_s=0.0),
    _scene("mu0", "no friction cap, mu = 0", mu=0.0),
    _scene("gn50", "large normal damping gamma_n = 50", gamma_n=50.0),
    _scene("gn500", "large normal damping gamma_n = 500", FINE_LADDER, gamma_n=500.0),
    Case(
        "gn50_pair",
        "creep",
        "two-body limit: free pair, m_eff 0.4475, gamma_n = 50",
        dict(body="pair", gamma_n=50.0),
    ),
    Case(
        "gn50_base",
        "creep",
        "two-body limit: grain d 0.9 on a base disk, m_eff 0.81, gamma_n = 50",
        dict(body="base", gamma_n=50.0),
    ),
    Case(
        "gn500_pair",
        "creep",
        "two-body limit: free pair, m_eff 0.4475, gamma_n = 500",
        dict(body="pair", gamma_n=500.0),
        FINE_LADDER,
    ),
    Case(
        "gn500_base",
        "creep",
        "two-body limit: grain d 0.9 on a base disk, m_eff 0.81, gamma_n = 500",
        dict(body="base", gamma_n=500.0),
        FINE_LADDER,
    ),
    Case(
        "damping_off",
        "energy",
        "gamma_n = gamma_s = mu = 0, base at rest (A = 0): energy",
        dict(s=8, h=4, A=0.0, gamma_n=0.0, gamma_s=0.0, mu=0.0),
    ),
    Case("impact_v2", "impact", "grain onto a fixed base disk at v = 2", dict(v=2.0)),
    Case("impact_v5", "impact", "grain onto a fixed base disk at v = 5", dict(v=5.0)),
    Case("impact_v8", "impact", "grain onto a fixed base disk at v = 8", dict(v=8.0)),
    Case("impact_v10", "impact", "grain onto a fixed base disk at v = 10", dict(v=10.0)),
]
CASE_BY_NAME = {c.name: c for c in CASES}
QUICK_CASES = ("paper", "gn500", "gn500_pair", "gn500_base", "damping_off", "impact_v10")
