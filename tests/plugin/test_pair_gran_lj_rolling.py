# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A grain (d = 1, m = 1, I = m d^2/8) sliding with omega = 0 on a fixed flat row of base disks
(d = 0.33, spacing 0.165, periodic in x) under gravity g = 5 ends rolling. Rigid-disk theory:
the tangential forces act at the contacts, so the angular momentum about the contact line,
m rho u - I omega, is conserved while the grain slips; once it rolls (u = -omega rho),
u / v0 = 1 / (1 + I / (m rho^2)), which is 2/3 for a rolling radius rho = R = 0.5.

Two properties of the soft model shift this (docs/model.md, not an error of the pair style):
- rolling radius: the resting grain floats where the weight balances the soft LJ repulsion, at
  r ~ 0.731 from its two supporting disks, beyond sigma_ij = 0.665 (the cutoff is 0.746). With
  the contact arm a_i = r sigma_i / (sigma_i + sigma_j) = 0.550 > R, zero slip at both contacts
  means u = rho |omega| with rho = a_i / cos(theta) = 0.553, so |u + omega R| never falls below
  ~(1 - R/rho) u ~ 3 % of v0: the onset of rolling is detected with the model's rho instead, and
  the rigid-disk value becomes 1 / (1 + I / (m rho^2)) = 0.710 (+6.5 % on 2/3).
- drag: the supporting disks are inclined by +-theta, so normal damping opposes the horizontal
  motion with a force ~ gamma_n u sum(sin^2 theta_k) (~0.2 u), during slip and rolling alike. It
  removes angular momentum about the contact line and lowers the rolling speed by a few %.
The first is tested with gamma_n switched off after settling (rigid-disk value within 1 %), the
second with the paper coefficients throughout (2/3 within 5 %, below the undamped value)."""

import numpy as np
import pytest
from scipy.optimize import brentq

from analysis import engines
from analysis.contact_physics import lj_force
from analysis.lammps_files import read_dump, read_dump_frames, write_sphere_data
from tests.support.decks import header

ENGINE = "launcher"
CUT = 2.0 ** (1.0 / 6.0)
D_GRAIN, M_GRAIN, D_BASE, SPACING, N_BASE = 1.0, 1.0, 0.33, 0.165, 256  # row width 42.24
R = 0.5 * D_GRAIN
INERTIA = M_GRAIN * D_GRAIN**2 / 8.0
G = 5.0
EPS, GAMMA_N, GAMMA_S, MU = 1.0, 5.0, 5.0, 0.5
DT = 0.005
SETTLE_STEPS = 2000  # 10 tau: the vertical oscillation decays as exp(-gamma_n t / 2m)
ROLL_STEPS = 300  # 1.5 tau: rolling sets in after < 0.3 tau
SLIP_FRACTION = 0.01  # onset: |u + omega rho| < 1 % of v0
V0S = (1.0, 2.0)

DECK = (
    header(boundary="p f p", newton="on")
    + """\
read_data roll.data
group grain type 1
pair_style gran/lj
pair_coeff * * %(eps)r %(gamma_n)r %(gamma_s)r %(mu)r
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
fix 1 grain nve/sphere disc
fix 2 all enforce2d
fix g grain gravity %(g)r vector 0 -1 0
timestep %(dt)r
thermo_modify norm no
thermo 1000
run %(settle)d
write_dump grain custom rest.dump id x y vx vy omegaz modify format float %%.17g
pair_coeff * * %(eps)r ${gamma_n_roll} %(gamma_s)r %(mu)r
velocity grain set ${v0} NULL NULL
reset_timestep 0
dump 1 grain custom 1 roll.dump id x y vx vy omegaz
dump_modify 1 format float %%.17g
run %(roll)d
"""
)


def disk_offsets():
    """Horizontal offsets of the row's disks from the grain, placed midway between two disks."""
    return (np.arange(-10, 10) + 0.5) * SPACING


def rest_geometry():
    """Independent equilibrium of the grain midway between two disks: height y where the
    vertical LJ forces of the disks within the cutoff carry m g; contact distance r, arm a_i and
    rolling radius rho = a_i / cos(theta) of the two (symmetric) supporting contacts."""
    sigma = 0.5 * (D_GRAIN + D_BASE)
    dx = disk_offsets()

    def excess(y):
        r = np.hypot(dx, y)
        inside = r < CUT * sigma
        return np.sum(lj_force(r[inside], sigma, EPS) * y / r[inside]) - M_GRAIN * G

    y = brentq(
        excess, 0.9 * sigma, np.sqrt((CUT * sigma) ** 2 - (0.5 * SPACING) ** 2) - 1e-12, xtol=1e-15
    )
    r = np.hypot(0.5 * SPACING, y)
    n_contacts = int(np.sum(np.hypot(dx, y) < CUT * sigma))
    arm = r * D_GRAIN / (D_GRAIN + D_BASE)
    rho = arm * r / y
    return dict(y=y, r=r, arm=arm, rho=rho, contacts=n_contacts, sigma=sigma)


def read_trajectory(path):
    """All snapshots of a one-atom dump: {column: array over time}, plus 'step'."""
    steps, frames = read_dump_frames(path)
    return {**{n: a[:, 0] for n, a in frames.items()}, "step": steps.astype(float)}


def run_roll(tmp_path, v0, gamma_n_roll):
    L = N_BASE * SPACING
    geo = rest_geometry()
    atoms = [dict(id=1, type=1, d=D_GRAIN, m=M_GRAIN, x=0.5 * L, y=geo["y"] + 0.01)]
    atoms += [dict(id=k + 2, type=2, d=D_BASE, x=(k + 0.5) * SPACING, y=0.0) for k in range(N_BASE)]
    assert abs(0.5 * L / SPACING - round(0.5 * L / SPACING)) < 1e-12  # grain midway between disks
    write_sphere_data(tmp_path / "roll.data", (0.0, L, -1.0, 6.0), atoms)
    deck = DECK % dict(
        eps=EPS,
        gamma_n=GAMMA_N,
        gamma_s=GAMMA_S,
        mu=MU,
        g=G,
        dt=DT,
        settle=SETTLE_STEPS,
        roll=ROLL_STEPS,
    )
    engines.run_lammps(
        deck, tmp_path, engine=ENGINE, variables=dict(v0=v0, gamma_n_roll=gamma_n_roll)
    ).check()
    rest = read_dump(tmp_path / "rest.dump")
    traj = read_trajectory(tmp_path / "roll.dump")
    traj["t"] = traj["step"] * DT
    return geo, rest, traj


def analyse(geo, traj, v0):
    u, w = traj["vx"], traj["omegaz"]
    slip_rho = np.abs(u + w * geo["rho"])
    slip_R = np.abs(u + w * R)
    below = np.nonzero(slip_rho < SLIP_FRACTION * v0)[0]
    assert len(below), f"v0={v0}: never rolls (min |u + omega rho| = {slip_rho.min():.3e})"
    k = below[0]
    after = (traj["t"] > traj["t"][k]) & (traj["t"] <= traj["t"][k] + 0.5)
    return dict(
        k=k,
        t=traj["t"][k],
        ratio=u[k] / v0,
        min_slip_R=slip_R.min() / v0,
        rolling_radius=np.mean(u[after] / -w[after]),
        slip_after=slip_rho[after].max() / v0,
    )


@pytest.fixture(scope="module")
def rolls(tmp_path_factory):
    out = {}
    for v0 in V0S:
        for gn in (0.0, GAMMA_N):
            geo, rest, traj = run_roll(tmp_path_factory.mktemp(f"roll_v{v0}_gn{gn}"), v0, gn)
            out[(v0, gn)] = (geo, rest, traj, analyse(geo, traj, v0))
    return out


def test_grain_settles_in_contact(rolls):
    """After settling, the grain is at rest at the independently computed equilibrium height."""
    geo = rest_geometry()
    print(
        f"\nrest: y = {geo['y']:.9f} (r = {geo['r']:.6f} = {geo['r'] / geo['sigma']:.4f} sigma_ij, "
        f"cutoff {CUT:.4f} sigma_ij), {geo['contacts']} contacts, arm a_i = {geo['arm']:.6f}, "
        f"rolling radius rho = {geo['rho']:.6f}"
    )
    for key, (_, rest, _, _) in rolls.items():
        y, vx, vy, w = rest["y"][0], rest["vx"][0], rest["vy"][0], rest["omegaz"][0]
        print(
            f"v0={key[0]}, gamma_n(roll)={key[1]} run: LAMMPS rest y = {y:.9f}, vx = {vx:.2e}, vy = {vy:.2e}, omega = {w:.2e}"
        )
        assert abs(y - geo["y"]) < 1e-6, f"rest height {y} differs from equilibrium {geo['y']}"
        assert abs(vx) < 1e-12 and abs(vy) < 1e-8 and abs(w) < 1e-12, "grain not at rest"
        assert geo["contacts"] == 2


@pytest.mark.parametrize("v0", V0S)
def test_rolls_at_rigid_disk_speed_without_normal_damping(rolls, v0):
    """gamma_n = 0 after settling (no drag): u / v0 = 1 / (1 + I / (m rho^2)) within 1 %.
    Tolerance: the onset threshold (slip < 1 % v0) leaves u up to 0.33 % v0 above the rolling
    value; rocking over the disks (height +-0.002) changes rho, hence the ratio, by ~0.3 %."""
    geo, _, traj, a = rolls[(v0, 0.0)]
    expected = 1.0 / (1.0 + INERTIA / (M_GRAIN * geo["rho"] ** 2))
    dev = a["ratio"] / expected - 1.0
    print(
        f"\nv0={v0}, gamma_n=0 while rolling: onset t = {a['t']:.3f}, u/v0 = {a['ratio']:.5f}; "
        f"rigid disk with rho={geo['rho']:.4f}: {expected:.5f} (dev {dev:+.2%}); "
        f"2/3 (rho = R): dev {a['ratio'] / (2 / 3) - 1:+.2%}; rolling radius u/|omega| = "
        f"{a['rolling_radius']:.5f}; max slip after onset {a['slip_after']:.2%} v0; "
        f"min |u + omega R| = {a['min_slip_R']:.2%} v0"
    )
    assert abs(dev) <= 0.01, f"u/v0 = {a['ratio']:.5f}, rigid-disk value {expected:.5f}"


@pytest.mark.parametrize("gamma_n", (0.0, GAMMA_N))
@pytest.mark.parametrize("v0", V0S)
def test_rolling_radius_is_contact_arm_over_cos_theta(rolls, v0, gamma_n):
    """Rolling (zero slip at the contacts) means u = rho |omega| with the docs/model.md contact arm
    (rho = 0.553), not the radius 0.5: checked on the mean of u / |omega| over 0.5 tau after the
    onset (1 %), while the slip stays small (< 2 % of v0, the grains rock over the disks)."""
    geo, _, _, a = rolls[(v0, gamma_n)]
    print(
        f"\nv0={v0} gamma_n={gamma_n}: <u/|omega|> = {a['rolling_radius']:.5f}, rho = "
        f"{geo['rho']:.5f}, R = {R}; max slip after onset {a['slip_after']:.2%} v0"
    )
    assert abs(a["rolling_radius"] / geo["rho"] - 1.0) < 0.01
    assert a["slip_after"] < 0.02


@pytest.mark.parametrize("v0", V0S)
def test_rolls_near_two_thirds_with_paper_coefficients(rolls, v0):
    """Paper coefficients throughout: u / v0 within 5 % of 2/3, and below the value without
    normal damping (the drag only removes angular momentum about the contact line). The
    tolerance: +6.5 % from the soft rolling radius, minus the drag, ~0.2 u during the
    0.2-0.3 tau of slip with effective inertia m: a 3-6 % loss."""
    _, _, _, a = rolls[(v0, GAMMA_N)]
    _, _, _, a0 = rolls[(v0, 0.0)]
    dev = a["ratio"] / (2.0 / 3.0) - 1.0
    print(
        f"\nv0={v0}, paper coefficients: onset t = {a['t']:.3f}, u/v0 = {a['ratio']:.5f} "
        f"= {a['ratio'] / (2 / 3):.4f} x 2/3 (dev {dev:+.2%}); without normal damping "
        f"{a0['ratio']:.5f}; min |u + omega R| over the run = {a['min_slip_R']:.2%} v0"
    )
    assert abs(dev) <= 0.05, f"u/v0 = {a['ratio']:.5f} is {dev:+.2%} from 2/3"
    assert a["ratio"] < a0["ratio"], "normal damping raised the rolling speed"
