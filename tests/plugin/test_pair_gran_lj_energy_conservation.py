# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Conservation laws of gran/lj in a 2D periodic gas of ~100 polydisperse grains (d in [0.9, 1],
m = d^2), no gravity, no base.

- gamma_n = gamma_s = mu = 0: the pair law is the conservative shifted LJ repulsion, so velocity
  Verlet conserves a shadow Hamiltonian: E = KE + PE fluctuates by O(dt^2) about a constant and
  does not drift. Measured at dt = 0.005, 0.0025, 0.00125 over the same physical time.
- paper damping and friction: every pair force is applied with opposite signs to the two grains,
  so the total linear momentum is conserved to round-off."""

import numpy as np
import pytest

from analysis import engines
from analysis.lammps_files import read_dump, read_thermo, write_sphere_data
from tests.support.decks import header

ENGINE = "launcher"
N_GRAINS = 100
CUT = 2.0 ** (1.0 / 6.0)
DTS = (0.005, 0.0025, 0.00125)
RUN_TIME = 20.0  # tau
SAMPLE = 0.005  # tau between energy samples: the same instants at every dt
RATIO_RANGE = (3.0, 5.5)  # rms(dt) / rms(dt/2); dt^2 scaling gives 4
SEED = 20010611


def gas(packing, seed=SEED):
    """N_GRAINS grains at random positions, no pair within the interaction cutoff (so PE = 0 at
    t = 0), unit speed in random directions, omega = 0. Returns (box, atoms, L)."""
    rng = np.random.default_rng(seed)
    d = rng.uniform(0.9, 1.0, N_GRAINS)
    L = float(np.sqrt(np.sum(np.pi * d**2 / 4) / packing))
    pos = np.zeros((0, 2))
    for i in range(N_GRAINS):
        for _ in range(100000):
            p = rng.uniform(0.0, L, 2)
            dx = p - pos
            dx -= L * np.round(dx / L)  # minimum image
            if np.all(np.hypot(dx[:, 0], dx[:, 1]) >= CUT * 0.5 * (d[i] + d[:i]) + 0.01):
                pos = np.vstack([pos, p])
                break
        else:
            raise RuntimeError("could not place the grains")
    phi = rng.uniform(0.0, 2.0 * np.pi, N_GRAINS)
    atoms = [
        dict(
            id=i + 1,
            type=1,
            d=float(d[i]),
            x=float(pos[i][0]),
            y=float(pos[i][1]),
            vx=float(np.cos(phi[i])),
            vy=float(np.sin(phi[i])),
            omega=0.0,
        )
        for i in range(N_GRAINS)
    ]
    return (0.0, L, 0.0, L), atoms, L


HEAD = (
    header(newton="on")
    + """\
read_data gas.data
group grains type 1
pair_style gran/lj
pair_coeff * * %(coeffs)s
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix 1 grains nve/sphere disc
fix 2 all enforce2d
timestep ${dt}
"""
)

ENERGY_DECK = (
    HEAD
    + """\
thermo_style custom step time ke pe etotal
thermo_modify norm no format float %%.17g
thermo ${every}
run ${nsteps}
write_dump all custom final.dump id x y vx vy omegaz modify format float %%.17g sort id
"""
)

MOMENTUM_DECK = (
    HEAD
    + """\
variable px atom mass*vx
variable py atom mass*vy
compute p all reduce sum v_px v_py
thermo_style custom step time c_p[1] c_p[2] ke pe
thermo_modify norm no format float %%.17g
thermo ${every}
run ${nsteps}
"""
)


# Each gas is chaotic: a few hard collisions dominate one realisation's fluctuation, so the
# scaling is measured on the mean variance over independent gases.
GASES = 4


@pytest.fixture(scope="module")
def energy_runs(tmp_path_factory):
    print(f"\ngas: {N_GRAINS} grains, packing fraction 0.3, {GASES} independent gases")
    out = {dt: [] for dt in DTS}
    for k in range(GASES):
        box, atoms, L = gas(packing=0.3, seed=SEED + 10 * k)
        for dt in DTS:
            cwd = tmp_path_factory.mktemp(f"energy_gas{k}_dt{dt}")
            write_sphere_data(cwd / "gas.data", box, atoms, ntypes=1)
            nsteps = int(round(RUN_TIME / dt))
            every = int(round(SAMPLE / dt))
            engines.run_lammps(
                ENERGY_DECK % dict(coeffs="1.0 0.0 0.0 0.0"),
                cwd,
                engine=ENGINE,
                variables=dict(dt=dt, nsteps=nsteps, every=every),
            ).check()
            t = read_thermo(cwd / "log.lammps")
            assert len(t["Step"]) == nsteps // every + 1
            out[dt].append((t, read_dump(cwd / "final.dump")))
    return out


def test_energy_fluctuation_scales_as_dt_squared(energy_runs):
    rms = {}
    for dt, runs in energy_runs.items():
        variances = []
        for t, final in runs:
            e = t["TotEng"]
            variances.append(float(np.var(e)))
            in_contact = float(np.mean(t["PotEng"] > 0.0))
            # the gas is actually colliding, and nothing rotates without tangential force
            assert t["PotEng"].max() > 1e-3 and in_contact > 0.5, "too few collisions to test"
            assert np.all(final["omegaz"] == 0.0), "grains rotate although gamma_s = mu = 0"
        rms[dt] = float(np.sqrt(np.mean(variances)))
        print(
            f"dt={dt}: rms(E-<E>) over {len(runs)} gases = {rms[dt]:.4e} "
            f"(single gases {', '.join(f'{np.sqrt(v):.2e}' for v in variances)})"
        )
    ratios = [rms[a] / rms[b] for a, b in zip(DTS, DTS[1:])]
    print("rms ratios for successive halvings of dt:", [f"{r:.3f}" for r in ratios])
    for (a, b), r in zip(zip(DTS, DTS[1:]), ratios):
        assert (
            RATIO_RANGE[0] <= r <= RATIO_RANGE[1]
        ), f"rms(E) ratio dt {a} / dt {b} = {r:.3f}, not ~4 (dt^2): rms {rms}"


def test_energy_does_not_drift(energy_runs):
    """Drift = slope of a linear fit of E(t) times the run time. Bound: 10x the rms fluctuation at
    that dt (a drifting integrator accumulates an error that grows with time, a conserving one
    only fluctuates; the fit slope of a stationary fluctuation is ~rms/sqrt(number of
    collisions)), and |drift| / E0 < 1e-4 at the smallest dt."""
    for dt, runs in energy_runs.items():
        for t, _ in runs:
            e, time = t["TotEng"], t["Time"]
            drift = drift_over_run(time, e)
            rms = float(np.std(e))
            print(
                f"dt={dt}: drift over {time[-1] - time[0]:.1f} tau = {drift:+.4e} "
                f"(drift/E0 = {drift / e[0]:+.3e}, drift/rms = {drift / rms:+.3f})"
            )
            assert abs(drift) < 10.0 * rms, f"dt={dt}: drift {drift:.3e} vs rms {rms:.3e}"
            if dt == min(DTS):
                assert abs(drift) / e[0] < 1e-4, f"dt={dt}: drift/E0 = {drift / e[0]:.3e}"


def drift_over_run(time, e):
    """Slope of a linear fit of E(t), times the run time."""
    return np.polyfit(time - time[0], e, 1)[0] * (time[-1] - time[0])


def test_momentum_conserved_with_damping(tmp_path):
    """Paper damping and friction, random omegas so that friction acts from the first contact:
    |P(t) - P(0)| < 1e-10 per grain at every step of 400 (2 tau at dt = 0.005)."""
    box, atoms, L = gas(packing=0.4, seed=SEED + 1)
    rng = np.random.default_rng(SEED + 2)
    for a in atoms:
        a["omega"] = float(rng.uniform(-2.0, 2.0))
    write_sphere_data(tmp_path / "gas.data", box, atoms, ntypes=1)
    engines.run_lammps(
        MOMENTUM_DECK % dict(coeffs="1.0 5.0 5.0 0.5"),
        tmp_path,
        engine=ENGINE,
        variables=dict(dt=0.005, nsteps=400, every=1),
    ).check()
    t = read_thermo(tmp_path / "log.lammps")
    p = np.stack([t["c_p[1]"], t["c_p[2]"]], axis=1)
    p0 = np.array(
        [sum(a["d"] ** 2 * a["vx"] for a in atoms), sum(a["d"] ** 2 * a["vy"] for a in atoms)]
    )
    dp = np.hypot(*(p - p[0]).T).max() / N_GRAINS
    loss = 1.0 - t["KinEng"][-1] / t["KinEng"][0]
    print(
        f"\nP(0) = {p[0]} (from the data file: {p0}); max |P(t) - P(0)| per grain = {dp:.3e}; "
        f"translational KE lost to damping: {100 * loss:.1f} %; max PE {t['PotEng'].max():.3f}"
    )
    assert np.allclose(p[0], p0, rtol=0, atol=1e-12), "initial momentum differs from the data file"
    assert loss > 0.05, "damping hardly acted: the test would not see a momentum leak"
    assert dp < 1e-10, f"momentum not conserved: max |P(t) - P(0)| per grain = {dp:.3e}"
