# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis stability: the largest stable time step per regime, and how the error
grows on the way there.

    python3 -m analysis stability [--cases CASE ... | all] [--engine launcher|plugin|reference]
        [--out runs/stability] [--quick] [--dts DT ...] [--refine N] [--jobs J] [--list]

Full suite: the 19 cases of --list, scene runs of 4 tau, 4 bisection steps, 8 impact phases
(about 4 minutes on one core). --quick: paper, gn500, gn500_pair, gn500_base, damping_off,
impact_v10 with 2 tau runs, 3 bisection steps, 4 phases (about 1 minute). Exit status 0 when
the suite ran (whatever it found), 1 when the engine is unavailable, 2 for bad arguments.

For every case the suite runs the same short simulation at each time step of a ladder
(default 0.00125 ... 0.04, doubling), then bisects (in log dt) between the largest stable and
the smallest unstable step. A run is *stable* when the engine finished it and its results are
complete and finite; it is *unstable* when the engine stopped it (non-zero exit: pair overlap
beyond overlap_limit, NaN velocity, lost grain). An engine that finishes with garbage (missing
or non-finite results, absurd speeds, a result wildly off the reference) is reported as
`diverged`, one killed by a signal as `crashed`: the engines are supposed to stop such runs
loudly. A run aborted with no message at all is unstable with reason `silent`. Runs that fail
for other reasons (`error`, `timeout`) do not count either way. For every stopped run the
suite records how it ended (the engine's ERROR line) and checks that no summary.json claims
success for it (LAMMPS: blocks_done == blocks; reference: "finished": true).

Error measures (each converges as dt -> 0; the reference is named per kind):

* scene (inputs/in.sawtooth, width 36 instead of 90 with the tooth width w = 90/s kept, so
  s = 20 -> 8 teeth, s = 45 -> 18; one block per cycle, no equilibration): the rms grain
  position difference, in grain diameters, after the first base cycle (t = 1/f: whole cycles
  are the only instants on a step at every dt, because the deck makes a cycle whole steps,
  dt_used = 1/(f round(1/(f dt)))), against a run from the same initial state at
  dt_ref = (smallest dt)/2. The cycle contains the fall onto the rising base and the first
  impacts. The layer is chaotic, so this is the integration error amplified over a few
  collision times; one cycle keeps it in the convergent regime (at f = 1 and 1.5, two and
  three cycles already saturate at 0.2-0.6 sigma). Statistics over a few cycles (mean
  kinetic energy, mean height) were rejected as the primary measure: from a chaotic state
  they carry a noise floor (~1e-3 relative) that hides the dt dependence. The deck's dump
  precision (6 digits) floors the measure at ~3e-5.
* energy (gamma_n = gamma_s = mu = 0, base at rest, A = 0; the scene's base and grains,
  gravity on): with no dissipation velocity Verlet conserves a shadow Hamiltonian, so
  E = KE + m g y + LJ pair energy (computed here from 17-digit dumps, independently of the
  engine's thermo) stays within O(dt^2) of E(0). Error = rms_t |E(t) - E(0)| / <KE>_t over
  the run: both fluctuation and drift, relative to the grains' kinetic energy.
* impact (a grain, d = 1, m = 1, hitting a fixed base disk, d = 0.33, head on at speed v,
  no gravity; several pairs whose cutoff entry falls at evenly spread phases of a step):
  error = |<e> - e_ode| / e_ode, the entry-phase mean of the restitution against the
  high-accuracy ODE of the normal law (tests/plugin/normal_ode.py). The worst single pair is
  recorded as error2. A finished run in which any pair comes back with e >= 1 (the damped
  collision created energy: the step does not resolve the contact) is `diverged`.
* creep (two-body damping limit: a free pair d = 1.0 + 0.9, m_eff = 0.4475, or a grain
  d = 0.9, m_eff = 0.81, on a fixed base disk; start at rest in contact at r = sigma_ij, no
  gravity, large gamma_n: the contact creeps open, overdamped, for tens of tau): error =
  |r(T) - r_ode(T)| / sigma_ij after T = 2 tau against a Radau solution of the same ODE.

Stability predictions:

* explicit damping: with the damping force taken at the half-step velocity, a contact's
  half-step relative velocity is multiplied each step by (1 - gamma_n dt / m_eff), so
  gamma_n dt / m_eff < 2 (with the LJ stiffness k = U''(r): k dt^2/m_eff + 2 gamma_n dt/m_eff
  < 4). The creep cases check this two-body bound: `two_body` = 2 m_eff / gamma_n, and
  `two_body_at_contact` with the stiffness at the start, r = sigma_ij (U'' = 456 eps/sigma^2;
  the contact then creeps open where U'' is smaller, so the limit lies between the two).
  In a layer a grain touches several grains: the relevant rate is the largest eigenvalue
  lambda_D of M^-1/2 D M^-1/2 (D the normal-damping matrix of the contact network; base disks
  fixed). For the initial square grid every row is a ring of touching grains whose alternating
  mode has lambda_D = 4 gamma_n / m = 2 gamma_n / m_eff: the bound halves, gamma_n dt / m_eff
  < 1. The suite computes lambda_D (and lambda_K of the LJ Hessian) on the reference run's
  configurations at t = 0 and at every whole cycle, and predicts dt_lin = root of
  lambda_K dt^2 + 2 lambda_D dt = 4: `network_initial` (t = 0), `network` (the smallest over
  the run), `network_max`. It is a linear bound. Where the stiffest mode sits on barely
  touching contacts (later configurations, grains in the valleys touching up to 4 base disks),
  exceeding it does not blow the run up: the oscillation opens the contacts past the cutoff
  and saturates (chattering contacts), a steep rise of the error but no engine stop. Impacts
  (nonlinear: the overlap_limit check) set the limit of the weakly damped cases below it.

Recommended safe dt: the largest tested dt whose error is below the case's tolerance (scene
0.05 grain diameters, energy 1e-3, impact 3 %, creep 1e-3 sigma_ij), with every smaller tested
dt stable, and at most half the largest stable dt (a short run proves less than a long one).

Outputs in --out: per case CASE/CASE.csv, one row per run: dt (requested), dt_used, status
(ok | unstable | diverged | crashed | error | timeout), exit_code, stop_reason (overlap | nan |
lost | unstable | silent: aborted without any message | not_stopped | other), message (the
engine's ERROR line), error, error2 (scene: rms velocity difference; energy: linear drift over
the run / <KE>; impact: worst single entry phase; creep: |r'(T) - r'_ode(T)|), wall_time (s),
summary_claims_success, role (ladder | bisection | reference); CASE/CASE.png (error vs dt,
log-log, stopped runs marked as crosses at the top, tolerance and predicted limits as lines);
the run directories CASE/dt_*/; and summary.csv, summary.json, summary.txt (the table).
"""

import argparse
import csv
import importlib.util
import json
import math
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from analysis import engines
from analysis.lammps_files import write_sphere_data

DECK = engines.REPO / "inputs" / "in.sawtooth"
INPUTS = engines.REPO / "inputs"
ENGINES = ("launcher", "plugin", "reference")

LADDER = (0.00125, 0.0025, 0.005, 0.01, 0.02, 0.04)
FINE_LADDER = (0.0003125, 0.000625) + LADDER       # for the strongly damped cases
PAPER_WIDTH = 90.0
WIDTH = 36.0                  # scene width here; the tooth width 90/s is kept
CUT = 2.0 ** (1.0 / 6.0)
MAX_SPEED = 1.0e3             # sigma/tau: a "finished" run with a faster grain is garbage
COMPARED_FRAME = 1            # scene trajectories are compared after the first whole cycle

TOLERANCE = {"scene": 0.05, "energy": 1e-3, "impact": 0.03, "creep": 1e-3}
MEASURE = {
    "scene": "rms grain position difference after one base cycle vs dt_ref = dt_min/2 [sigma]",
    "energy": "rms |E(t) - E(0)| / <KE>, damping off",
    "impact": "|<e> - e_ode| / e_ode, restitution on a base disk (entry-phase mean)",
    "creep": "|r(T) - r_ode(T)| / sigma_ij, damped contact creeping open, T = 2 tau",
}
SAFETY = 0.5                  # safe dt <= SAFETY x largest stable dt

# Two-body masses of the damping-limit cases
D_PAIR = (1.0, 0.9)
M_EFF_PAIR = D_PAIR[0] ** 2 * D_PAIR[1] ** 2 / (D_PAIR[0] ** 2 + D_PAIR[1] ** 2)   # 0.4475
D_ON_BASE = 0.9
M_EFF_BASE = D_ON_BASE ** 2                                                       # 0.81
D_BASE = 0.33
M_EFF_NOMINAL = {"pair": 0.45, "base": 0.8}   # the round values


@dataclass
class Settings:
    """What distinguishes --quick from the full suite."""
    scene_time: float = 4.0       # tau of the scene runs (whole cycles; at least one)
    energy_time: float = 4.0      # tau of the damping-off runs
    impact_phases: int = 8        # entry phases per impact speed
    creep_time: float = 2.0       # tau
    refine: int = 4               # bisection steps between largest stable and smallest unstable
    timeout: float = 900.0        # s per run


FULL = Settings()
QUICK = Settings(scene_time=2.0, energy_time=2.0, impact_phases=4, creep_time=2.0, refine=3)


@dataclass
class Case:
    name: str
    kind: str                     # scene | energy | impact | creep
    description: str
    params: dict = field(default_factory=dict)
    dts: tuple = LADDER

    @property
    def tolerance(self):
        return TOLERANCE[self.kind]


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
    Case("gn50_pair", "creep", "two-body limit: free pair, m_eff 0.4475, gamma_n = 50",
         dict(body="pair", gamma_n=50.0)),
    Case("gn50_base", "creep", "two-body limit: grain d 0.9 on a base disk, m_eff 0.81, "
         "gamma_n = 50", dict(body="base", gamma_n=50.0)),
    Case("gn500_pair", "creep", "two-body limit: free pair, m_eff 0.4475, gamma_n = 500",
         dict(body="pair", gamma_n=500.0), FINE_LADDER),
    Case("gn500_base", "creep", "two-body limit: grain d 0.9 on a base disk, m_eff 0.81, "
         "gamma_n = 500", dict(body="base", gamma_n=500.0), FINE_LADDER),
    Case("damping_off", "energy", "gamma_n = gamma_s = mu = 0, base at rest (A = 0): energy",
         dict(s=8, h=4, A=0.0, gamma_n=0.0, gamma_s=0.0, mu=0.0)),
    Case("impact_v2", "impact", "grain onto a fixed base disk at v = 2", dict(v=2.0)),
    Case("impact_v5", "impact", "grain onto a fixed base disk at v = 5", dict(v=5.0)),
    Case("impact_v8", "impact", "grain onto a fixed base disk at v = 8", dict(v=8.0)),
    Case("impact_v10", "impact", "grain onto a fixed base disk at v = 10", dict(v=10.0)),
]
CASE_BY_NAME = {c.name: c for c in CASES}
QUICK_CASES = ("paper", "gn500", "gn500_pair", "gn500_base", "damping_off", "impact_v10")


# ------------------------------------------------------------------------------------------
# one run


@dataclass
class RunPoint:
    case: str
    dt: float                     # requested
    dt_used: float
    status: str = "ok"            # ok | unstable | diverged | crashed | error | timeout
    exit_code: int = 0
    stop_reason: str = ""         # step | overlap | nan | lost | unstable | silent | other | not_stopped
    message: str = ""
    error: float = float("nan")
    error2: float = float("nan")
    wall_time: float = 0.0
    summary_claims_success: bool = False
    role: str = "ladder"          # ladder | bisection | reference
    run_dir: str = ""

    @property
    def stable(self):
        return self.status == "ok"


def engine_available(engine):
    """(True, '') or (False, why)."""
    try:
        p = engines.paths()
    except FileNotFoundError as e:
        return False, str(e)
    if engine == "reference":
        exe = p.get("reference") or ""
        if not exe or not Path(exe).exists():
            return False, ("the reference kernel (sawtooth-ref) is not in this build "
                           f"({engines.build_dir()}): paths()['reference'] = {exe!r}")
        return True, ""
    if engine == "plugin" and not p.get("plugin_host"):
        return False, "no PLUGIN host configured in this build"
    exe = p.get("launcher") if engine == "launcher" else p.get("plugin_host")
    if not exe or not Path(exe).exists():
        return False, f"{engine} executable {exe!r} does not exist"
    return True, ""


def scene_dt_used(f, dt):
    """The deck's (and the reference kernel's) step: a cycle is N = round(1/(f dt)) steps."""
    n = max(1, int(round(1.0 / (f * dt))))
    return 1.0 / (f * n), n


_LOCATION = re.compile(r"\s*\((?:/|src/)[^()]*:\d+\)\s*$")


def stop_message(text):
    """The engine's own account of why it stopped: the first ERROR line (LAMMPS) or the
    sawtooth-ref diagnostic, without the source location; '' if there is none."""
    lines = text.splitlines()
    for line in lines:
        if line.startswith("ERROR"):
            return _LOCATION.sub("", line).strip()
    for line in lines:
        if line.startswith("sawtooth-ref:") and ("UNSTABLE" in line or "error" in line):
            return line.strip()
    return ""


# the machine-readable tags both engines put first in their stop messages ("[step_limit] ...")
STOP_TAGS = {"step_limit": "step", "overlap_limit": "overlap", "non_finite": "nan",
             "lost_grains": "lost"}
_TAG = re.compile(r"\[(\w+)\]")


def stop_reason(message, exit_code, engine):
    tag = _TAG.search(message)
    if tag and tag.group(1) in STOP_TAGS:
        return STOP_TAGS[tag.group(1)]
    # LAMMPS's own errors carry no tag
    m = message.lower()
    if "step_limit" in m or "not resolved" in m:
        return "step"
    if "overlap" in m or "closer than" in m:
        return "overlap"
    if "nan" in m or "not finite" in m or "non-finite" in m or "inf" in m.split():
        return "nan"
    if "lost" in m or "escaped" in m or "left the box" in m:
        return "lost"
    if "unstable" in m or (engine == "reference" and exit_code == 3):
        return "unstable"
    return "other"


def classify(point, res, engine):
    """Fills status, exit code, reason and message from a finished engine process. A run
    aborted through MPI_ABORT (LAMMPS error->one, raised on one rank during the run: the pair
    style's overlap/NaN check, the fix's NaN check) without any ERROR line is recorded as
    unstable with reason 'silent': the engine stopped but did not say why."""
    point.exit_code = res.returncode
    if res.returncode == 0:
        return
    point.message = stop_message(res.output)
    log = Path(res.cwd) / "log.lammps"
    if not point.message and log.exists():
        point.message = stop_message(log.read_text(errors="replace"))
    if point.message:
        point.stop_reason = stop_reason(point.message, res.returncode, engine)
        point.status = "unstable" if point.stop_reason != "other" else "error"
    elif res.returncode < 0 and "timeout after" not in res.output:
        point.status, point.stop_reason = "crashed", f"signal {-res.returncode}"
        point.message = f"killed by signal {-res.returncode} (a crash, not a stop)"
    elif "MPI_ABORT was invoked" in res.output:
        point.status, point.stop_reason = "unstable", "silent"
        point.message = (f"exit {res.returncode} through MPI_ABORT without an ERROR line "
                         "on screen or in log.lammps")
    else:
        tail = [l for l in res.output.splitlines() if l.strip()][-1:] or [""]
        point.status, point.stop_reason = "error", "other"
        point.message = f"exit {res.returncode} without an ERROR line; last output: {tail[0][:200]}"
    if res.returncode == -9 and "timeout after" in res.output:
        point.status, point.stop_reason = "timeout", "other"


def summary_claims_success(run_dir):
    """Does a summary.json in run_dir say the run completed?"""
    f = Path(run_dir) / "summary.json"
    if not f.exists():
        return False
    try:
        d = json.loads(f.read_text())
    except (ValueError, OSError):
        return False
    if "finished" in d:
        return bool(d["finished"])
    return d.get("blocks_done") is not None and d.get("blocks_done") == d.get("blocks")


def run_engine(engine, run_dir, lammps_deck=None, lammps_vars=None, ref_args=None,
               timeout=900.0, clean=True):
    """Runs one engine process in run_dir (emptied first when clean). LAMMPS gets a deck and
    -var variables; the reference kernel gets --name value options (out is set to run_dir)."""
    run_dir = Path(run_dir)
    if clean and run_dir.exists():
        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    start = time.time()
    if engine == "reference":
        cmd = [engines.paths()["reference"]]
        for k, v in {**(ref_args or {}), "out": str(run_dir)}.items():
            cmd += [f"--{k}", str(v)]
        try:
            proc = subprocess.run(cmd, cwd=run_dir, capture_output=True, text=True,
                                  timeout=timeout, stdin=subprocess.DEVNULL)
            res = engines.Result(proc.returncode, proc.stdout, proc.stderr, run_dir)
        except subprocess.TimeoutExpired as e:
            out = e.stdout.decode(errors="replace") if isinstance(e.stdout, bytes) \
                else (e.stdout or "")
            res = engines.Result(-9, out, f"timeout after {timeout} s", run_dir)
    else:
        try:
            res = engines.run_lammps(lammps_deck, run_dir, variables=lammps_vars, mode=engine,
                                     timeout=timeout)
        except subprocess.TimeoutExpired:
            res = engines.Result(-9, "", f"timeout after {timeout} s", run_dir)
    res.wall_time = time.time() - start
    return res


# ------------------------------------------------------------------------------------------
# reading outputs


def read_frames(path):
    """Every snapshot of a LAMMPS text dump: list of (step, {column: array sorted by id})."""
    text = Path(path).read_text()
    frames = []
    for chunk in text.split("ITEM: TIMESTEP\n")[1:]:
        lines = chunk.splitlines()
        step = int(lines[0])
        k = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
        names = lines[k].split()[2:]
        body = [l for l in lines[k + 1:] if l.strip()]
        a = np.array([[float(x) for x in l.split()] for l in body]) if body else \
            np.zeros((0, len(names)))
        if len(a):
            a = a[np.argsort(a[:, names.index("id")])]
        frames.append((step, {n: a[:, i] for i, n in enumerate(names)}))
    return frames


def read_data_atoms(path):
    """Atoms (and Velocities) of a LAMMPS data file, atom_style sphere: dict of arrays by id."""
    lines = Path(path).read_text().splitlines()
    atoms, vel, section = {}, {}, None
    for raw in lines:
        line = raw.split("#")[0].strip()
        if not line:
            continue
        if line in ("Atoms", "Velocities"):
            section = line
            continue
        if line[0].isalpha():
            section = None
            continue
        w = line.split()
        if section == "Atoms" and len(w) >= 7:
            atoms[int(w[0])] = (int(w[1]), float(w[2]), float(w[4]), float(w[5]))
        elif section == "Velocities" and len(w) >= 7:
            vel[int(w[0])] = (float(w[1]), float(w[2]), float(w[6]))
    ids = np.array(sorted(atoms))
    out = {"id": ids.astype(float),
           "type": np.array([atoms[i][0] for i in ids], float),
           "radius": np.array([0.5 * atoms[i][1] for i in ids]),
           "x": np.array([atoms[i][2] for i in ids]),
           "y": np.array([atoms[i][3] for i in ids])}
    out["vx"] = np.array([vel.get(i, (0.0, 0.0, 0.0))[0] for i in ids])
    out["vy"] = np.array([vel.get(i, (0.0, 0.0, 0.0))[1] for i in ids])
    out["omegaz"] = np.array([vel.get(i, (0.0, 0.0, 0.0))[2] for i in ids])
    return out


def read_reference_frames(traj_path, data_path):
    """Frames of a sawtooth-ref --trajectory file (grains only: step id x y vx vy omega), with
    type and radius from its --write_data file; base disks are added at their data-file
    positions (the frames used here are taken at whole cycles, where the base is at rest
    position, or with A = 0)."""
    data = read_data_atoms(data_path)
    by_id = {int(i): k for k, i in enumerate(data["id"])}
    rows = np.loadtxt(traj_path, ndmin=2)
    frames = []
    base = data["type"] == 2
    for step in np.unique(rows[:, 0]):
        r = rows[rows[:, 0] == step]
        r = r[np.argsort(r[:, 1])]
        k = np.array([by_id[int(i)] for i in r[:, 1]], int)
        fr = {"id": r[:, 1], "type": np.ones(len(r)), "radius": data["radius"][k],
              "x": r[:, 2], "y": r[:, 3], "vx": r[:, 4], "vy": r[:, 5], "omegaz": r[:, 6]}
        if base.any():
            for name in fr:
                src = {"type": data["type"], "radius": data["radius"], "id": data["id"],
                       "x": data["x"], "y": data["y"]}.get(name)
                extra = src[base] if src is not None else np.zeros(int(base.sum()))
                fr[name] = np.concatenate([fr[name], extra])
            order = np.argsort(fr["id"])
            fr = {n: a[order] for n, a in fr.items()}
        frames.append((int(step), fr))
    return frames


# ------------------------------------------------------------------------------------------
# physics helpers: LJ, energy, contact networks, ODEs


def lj_energy(r, sigma, eps=1.0):
    sr6 = (sigma / r) ** 6
    return 4.0 * eps * (sr6 * sr6 - sr6) + eps


def lj_force(r, sigma, eps=1.0):
    sr6 = (sigma / r) ** 6
    return 48.0 * eps / r * (sr6 * sr6 - 0.5 * sr6)


def lj_curvature(r, sigma, eps=1.0):
    """U''(r) of the LJ pair energy."""
    return 4.0 * eps * (156.0 * sigma ** 12 / r ** 14 - 42.0 * sigma ** 6 / r ** 8)


def contact_pairs(frame, width):
    """Pairs (i, j, dx, dy, r, sigma_ij) within the cutoff, base-base excluded; x periodic."""
    from scipy.spatial import cKDTree
    x = np.mod(frame["x"], width)
    x[x >= width] -= width                          # np.mod(-1e-17, L) == L
    y = frame["y"] - frame["y"].min()
    ybox = 2.0 * (y.max() + 10.0)
    tree = cKDTree(np.c_[x, y], boxsize=[width, ybox])
    reach = CUT * 2.0 * frame["radius"].max()
    pairs = tree.query_pairs(reach, output_type="ndarray")
    if len(pairs) == 0:
        return (np.zeros(0, int),) * 2 + (np.zeros(0),) * 4
    i, j = pairs[:, 0], pairs[:, 1]
    grain = frame["type"] == 1
    keep = grain[i] | grain[j]
    i, j = i[keep], j[keep]
    dx = x[i] - x[j]
    dx -= width * np.round(dx / width)
    dy = frame["y"][i] - frame["y"][j]
    r = np.hypot(dx, dy)
    sigma = frame["radius"][i] + frame["radius"][j]
    inside = r < CUT * sigma
    return i[inside], j[inside], dx[inside], dy[inside], r[inside], sigma[inside]


def total_energy(frame, width, g):
    """E = sum over grains of m v^2/2 + I omega^2/2 + m g y (m = d^2, I = m d^2/8), plus the
    shifted LJ energy of every grain-grain and grain-base pair within the cutoff. Returns
    (E, KE)."""
    grain = frame["type"] == 1
    d = 2.0 * frame["radius"][grain]
    m = d * d
    ke = 0.5 * np.sum(m * (frame["vx"][grain] ** 2 + frame["vy"][grain] ** 2)) \
        + 0.5 * np.sum(m * d * d / 8.0 * frame["omegaz"][grain] ** 2)
    pe_g = np.sum(m * g * frame["y"][grain])
    _, _, _, _, r, sigma = contact_pairs(frame, width)
    return ke + pe_g + float(np.sum(lj_energy(r, sigma))), ke


def network_rates(frame, width, gamma_n, eps=1.0):
    """Largest eigenvalues of M^-1/2 D M^-1/2 (normal damping) and M^-1/2 K M^-1/2 (LJ
    Hessian) of the grains' contact network (base disks fixed), translation only."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.linalg import eigsh
    grain = frame["type"] == 1
    index = -np.ones(len(grain), int)
    index[grain] = np.arange(int(grain.sum()))
    ng = int(grain.sum())
    i, j, dx, dy, r, sigma = contact_pairs(frame, width)
    if len(r) == 0:
        return 0.0, 0.0
    n = np.stack([dx / r, dy / r], axis=1)
    nn = n[:, :, None] * n[:, None, :]
    eye = np.eye(2)[None]
    hess = lj_curvature(r, sigma, eps)[:, None, None] * nn \
        + (-lj_force(r, sigma, eps) / r)[:, None, None] * (eye - nn)
    damp = gamma_n * nn
    minv = 1.0 / np.sqrt((2.0 * frame["radius"][grain]) ** 2)

    def assemble(blocks):
        rows, cols, vals = [], [], []
        for a, b, sign in ((i, i, 1.0), (j, j, 1.0), (i, j, -1.0), (j, i, -1.0)):
            ia, ib = index[a], index[b]
            ok = (ia >= 0) & (ib >= 0)
            for p in range(2):
                for q in range(2):
                    rows.append(2 * ia[ok] + p)
                    cols.append(2 * ib[ok] + q)
                    vals.append(sign * blocks[ok, p, q] * minv[ia[ok]] * minv[ib[ok]])
        mat = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(2 * ng, 2 * ng)).tocsr()
        if 2 * ng <= 1200:
            return float(np.linalg.eigvalsh(mat.toarray())[-1])
        return float(eigsh(mat, k=1, which="LA", return_eigenvectors=False, tol=1e-6)[0])

    lam_d = assemble(damp) if gamma_n > 0 else 0.0
    return lam_d, assemble(hess)


def linear_limit(lam_d, lam_k):
    """Largest dt with lam_k dt^2 + 2 lam_d dt < 4 (velocity Verlet, damping at the half-step
    velocity; exact for one mode, and for two bodies)."""
    lam_k = max(lam_k, 0.0)
    if lam_k <= 0.0:
        return 2.0 / lam_d if lam_d > 0 else math.inf
    return (-lam_d + math.sqrt(lam_d * lam_d + 4.0 * lam_k)) / lam_k


_normal_ode = None


def normal_ode():
    """tests/plugin/normal_ode.py (the independent ODE of the normal law), loaded by path."""
    global _normal_ode
    if _normal_ode is None:
        path = engines.REPO / "tests" / "plugin" / "normal_ode.py"
        spec = importlib.util.spec_from_file_location("sawtooth_normal_ode", path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        _normal_ode = mod
    return _normal_ode


def creep_ode(r0, sigma, m_eff, gamma_n, t_end, eps=1.0):
    """(r, r') at t_end of m_eff r'' = F_LJ(r) - gamma_n r' (force only inside the cutoff)
    from rest at r0: Radau at rtol 1e-11, cross-checked with DOP853."""
    from scipy.integrate import solve_ivp
    rc = CUT * sigma

    def rhs(t, y):
        f = lj_force(y[0], sigma, eps) - gamma_n * y[1] if y[0] < rc else 0.0
        return [y[1], f / m_eff]

    out = []
    for method in ("Radau", "DOP853"):
        sol = solve_ivp(rhs, (0.0, t_end), [r0, 0.0], method=method, rtol=1e-11, atol=1e-13)
        if sol.status != 0:
            raise RuntimeError(f"creep ODE failed: {sol.message}")
        out.append((sol.y[0, -1], sol.y[1, -1]))
    if abs(out[0][0] - out[1][0]) > 1e-8 * sigma:
        raise RuntimeError(f"creep ODE solvers disagree: {out}")
    return out[0]


def creep_bodies(body):
    """(diameters, m_eff, sigma_ij, second body fixed?)"""
    if body == "pair":
        return D_PAIR, M_EFF_PAIR, 0.5 * sum(D_PAIR), False
    return (D_ON_BASE, D_BASE), M_EFF_BASE, 0.5 * (D_ON_BASE + D_BASE), True


def two_body_limit(body, gamma_n, eps=1.0):
    """Exact linear limit of the creep case at its start (r = sigma_ij): with
    a = gamma_n dt/m_eff, b = U''(r) dt^2/m_eff, stable iff b + 2 a < 4 (and a < 2)."""
    _, m_eff, sigma, _ = creep_bodies(body)
    return linear_limit(gamma_n / m_eff, lj_curvature(sigma, sigma, eps) / m_eff)


# ------------------------------------------------------------------------------------------
# the kinds of run


def scene_params(case):
    return dict(width=WIDTH, **case.params)


def run_scene_point(case, dt, engine, run_dir, settings):
    """One scene run: cycles covering settings.scene_time, one block per cycle, positions at
    every whole cycle."""
    p = scene_params(case)
    f = float(p.get("f", 0.5))
    dt_used, n = scene_dt_used(f, dt)
    cycles = max(1, int(math.ceil(settings.scene_time * f - 1e-9)))
    point = RunPoint(case.name, dt, dt_used, run_dir=str(run_dir))
    common = dict(p, dt=repr(dt), cycles=cycles, equilibrate=0, blocks=cycles, strata="no")
    if engine == "reference":
        args = dict(common, trajectory=str(Path(run_dir) / "trajectory.txt"), every=n,
                    write_data=str(Path(run_dir) / "final.data"))
        res = run_engine(engine, run_dir, ref_args=args, timeout=settings.timeout)
    else:
        variables = dict(common, inputs=str(INPUTS), out=str(Path(run_dir).resolve()),
                         dump_every=n, restart_every=1000)
        res = run_engine(engine, run_dir, DECK, variables, timeout=settings.timeout)
    point.wall_time = res.wall_time
    classify(point, res, engine)
    point.summary_claims_success = summary_claims_success(run_dir)
    frames = None
    if point.exit_code == 0:
        why = ""
        try:
            frames = scene_frames(run_dir, engine)
        except Exception as e:                                  # noqa: BLE001
            why = f"no readable trajectory ({e})"
        if not why:
            why = check_finished_scene(frames, run_dir, cycles * n, point.summary_claims_success)
        if why:
            point.status, point.stop_reason, point.message = "diverged", "not_stopped", why
            frames = None
    return point, frames


def scene_frames(run_dir, engine):
    run_dir = Path(run_dir)
    if engine == "reference":
        return read_reference_frames(run_dir / "trajectory.txt", run_dir / "final.data")
    return read_frames(run_dir / "trajectory.dump")


def check_finished_scene(frames, run_dir, nsteps, claims_success):
    """Why a run that exited 0 is not a valid result ('' if it is)."""
    if not claims_success:
        return "exit 0 but summary.json missing or incomplete"
    try:
        s = json.loads((Path(run_dir) / "summary.json").read_text())
        v = s["overall"]["v"]
        if v is None or not math.isfinite(v):
            return f"exit 0 but the summary's overall flow is {v}"
    except (ValueError, KeyError, OSError) as e:
        return f"exit 0 but summary.json unreadable ({e})"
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


def trajectory_difference(frames, ref_frames, k, width=WIDTH):
    """(rms position difference, rms velocity difference) of the grains at frame k."""
    a, b = frames[k][1], ref_frames[k][1]
    ga, gb = a["type"] == 1, b["type"] == 1
    if not np.array_equal(a["id"][ga], b["id"][gb]):
        raise ValueError("different grains in the two runs")
    dx = a["x"][ga] - b["x"][gb]
    dx -= width * np.round(dx / width)
    dy = a["y"][ga] - b["y"][gb]
    dv2 = (a["vx"][ga] - b["vx"][gb]) ** 2 + (a["vy"][ga] - b["vy"][gb]) ** 2
    return float(np.sqrt(np.mean(dx * dx + dy * dy))), float(np.sqrt(np.mean(dv2)))


ENERGY_DECK = """\
# sawtooth stability suite: the scene's base and grains with their own dynamics, 17-digit dumps
variable inputs index inputs
include ${inputs}/setup.lmp
include ${inputs}/parameters.lmp
include ${inputs}/scene.lmp
include ${inputs}/dynamics.lmp
thermo_style custom step time ke pe
thermo_modify lost error norm no flush yes format float %.17g
thermo ${stab_every}
dump e all custom ${stab_every} energy.dump id type x y radius vx vy omegaz
dump_modify e sort id format float %.17g
run ${stab_steps}
"""

ENERGY_SAMPLE = 0.04          # tau between energy samples (the largest ladder dt)


def run_energy_point(case, dt, engine, run_dir, settings):
    p = dict(width=WIDTH, **case.params)
    f = float(p.get("f", 0.5))
    dt_used, _ = scene_dt_used(f, dt)
    steps = int(round(settings.energy_time / dt_used))
    every = max(1, int(round(ENERGY_SAMPLE / dt_used)))
    point = RunPoint(case.name, dt, dt_used, run_dir=str(run_dir))
    if engine == "reference":
        args = dict(p, dt=repr(dt), steps=steps, every=every,
                    trajectory=str(Path(run_dir) / "trajectory.txt"),
                    write_data=str(Path(run_dir) / "final.data"))
        res = run_engine(engine, run_dir, ref_args=args, timeout=settings.timeout)
    else:
        variables = dict(p, dt=repr(dt), inputs=str(INPUTS), stab_every=every,
                         stab_steps=steps)
        res = run_engine(engine, run_dir, ENERGY_DECK, variables, timeout=settings.timeout)
    point.wall_time = res.wall_time
    classify(point, res, engine)
    point.summary_claims_success = summary_claims_success(run_dir)
    if point.exit_code != 0:
        return point, None
    try:
        frames = scene_frames(run_dir, engine) if engine == "reference" else \
            read_frames(Path(run_dir) / "energy.dump")
    except Exception as e:                                      # noqa: BLE001
        point.status, point.stop_reason, point.message = "diverged", "not_stopped", \
            f"no readable trajectory ({e})"
        return point, None
    g = float(p.get("g", 5.0))
    e, ke = [], []
    for _, fr in frames:
        ei, ki = total_energy(fr, WIDTH, g)
        e.append(ei)
        ke.append(ki)
    e, ke = np.array(e), np.array(ke)
    t = np.array([s for s, _ in frames]) * dt_used
    if len(frames) < 3 or frames[-1][0] != steps or not np.all(np.isfinite(e)):
        point.status, point.stop_reason, point.message = "diverged", "not_stopped", \
            "exit 0 but the energy series is incomplete or not finite"
        return point, None
    point.error = float(np.sqrt(np.mean((e - e[0]) ** 2)) / np.mean(ke))
    # error2: drift (slope of a linear fit times the run time) relative to <KE>
    point.error2 = float(np.polyfit(t - t[0], e, 1)[0] * (t[-1] - t[0]) / np.mean(ke))
    if not point.error < 1.0:
        point.status, point.stop_reason = "diverged", "not_stopped"
        point.message = f"exit 0 but the energy changed by {point.error:.3g} x <KE>"
    return point, (t, e, ke)


TWO_BODY_DECK = """\
# sawtooth stability suite: isolated contacts (impacts, creep); 17-digit final state
if "$(is_defined(variable,plugin))" then "plugin load ${plugin}"
dimension 2
units lj
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
newton on
read_data bodies.data
group grains type 1
pair_style gran/lj
pair_coeff * * 1.0 ${gamma_n} ${gamma_s} ${mu}
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
fix integrate grains nve/sphere disc
fix two_d all enforce2d
timestep ${dt}
thermo_style custom step
thermo_modify lost error
thermo ${stab_steps}
run ${stab_steps}
write_dump all custom final.dump id type x y vx vy omegaz modify format float %.17g sort id
"""

ROW = 3.0
BOX_X = 40.0


def run_bodies(case, dt_used, steps, atoms, box, engine, run_dir, settings, coeffs):
    """Runs a few isolated bodies from a data file: the TWO_BODY_DECK on LAMMPS, or the
    reference kernel with --from_data (A = 0, g = 0; f chosen so that its dt rounding keeps
    dt_used). Returns the Result and the final state (dict of arrays sorted by id, or None)."""
    run_dir = Path(run_dir)
    if run_dir.exists():
        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True)
    write_sphere_data(run_dir / "bodies.data", box, atoms)
    gamma_n, gamma_s, mu = coeffs
    if engine == "reference":
        args = dict(from_data=str(run_dir / "bodies.data"), steps=steps, dt=repr(dt_used),
                    f=repr(1.0 / (1000.0 * dt_used)), A=0.0, g=0.0, gamma_n=gamma_n,
                    gamma_s=gamma_s, mu=mu, write_data=str(run_dir / "final.data"))
        res = run_engine(engine, run_dir, ref_args=args, timeout=settings.timeout, clean=False)
        final = run_dir / "final.data"
        state = read_data_atoms(final) if res.returncode == 0 and final.exists() else None
    else:
        res = run_engine(engine, run_dir, TWO_BODY_DECK,
                         dict(dt=repr(dt_used), stab_steps=steps, gamma_n=gamma_n,
                              gamma_s=gamma_s, mu=mu), timeout=settings.timeout, clean=False)
        final = run_dir / "final.dump"
        state = read_frames(final)[-1][1] if res.returncode == 0 and final.exists() else None
    return res, state


def impact_layout(v, dt, phases):
    """Grains (d = 1, m = 1) at speed v towards fixed base disks, one pair per row, entry
    into the cutoff at phase (k + 1/2)/phases of a step."""
    sigma = 0.5 * (1.0 + D_BASE)
    atoms = []
    for k in range(phases):
        gap = 1e-3 + (k + 0.5) / phases * v * dt
        y = ROW * (k + 0.5)
        x0 = 0.5 * BOX_X
        atoms.append(dict(id=2 * k + 1, type=1, d=1.0, x=x0 - CUT * sigma - gap, y=y, vx=v))
        atoms.append(dict(id=2 * k + 2, type=2, d=D_BASE, x=x0, y=y))
    return (0.0, BOX_X, 0.0, ROW * phases), atoms, sigma


def run_impact_point(case, dt, engine, run_dir, settings, e_ode, t_contact):
    v = case.params["v"]
    phases = settings.impact_phases
    box, atoms, sigma = impact_layout(v, dt, phases)
    run_time = 2.0 * t_contact + 0.1                # approach <= ~1 step, exit well separated
    steps = max(2, int(math.ceil(run_time / dt)))
    point = RunPoint(case.name, dt, dt, run_dir=str(run_dir))
    res, state = run_bodies(case, dt, steps, atoms, box, engine, run_dir, settings,
                            (5.0, 5.0, 0.5))
    point.wall_time = res.wall_time
    classify(point, res, engine)
    point.summary_claims_success = summary_claims_success(run_dir)
    if point.exit_code != 0:
        return point
    if state is None:
        point.status, point.stop_reason, point.message = "diverged", "not_stopped", \
            "exit 0 but no final state"
        return point
    ids = {int(i): n for n, i in enumerate(state["id"])}
    e = []
    for k in range(phases):
        gi, bi = ids.get(2 * k + 1), ids.get(2 * k + 2)
        if gi is None or bi is None:
            point.status, point.stop_reason = "diverged", "not_stopped"
            point.message = f"exit 0 but the pair of phase {k} is missing"
            return point
        sep = state["x"][bi] - state["x"][gi]
        sep -= BOX_X * np.round(sep / BOX_X)
        vx = state["vx"][gi]
        if not (np.isfinite(vx) and abs(sep) > CUT * sigma and vx < 0.0):
            point.status, point.stop_reason = "diverged", "not_stopped"
            point.message = (f"exit 0 but phase {k} did not rebound (separation {sep:.4g}, "
                             f"vx {vx:.4g})")
            return point
        e.append(-vx / v)
    e = np.array(e)
    point.error = float(abs(e.mean() - e_ode) / e_ode)
    point.error2 = float(np.max(np.abs(e - e_ode)) / e_ode)
    if not (point.error2 < 1.0 and e.max() < 1.0):
        # a damped collision cannot return more energy than it got: e >= 1 is garbage
        point.status, point.stop_reason = "diverged", "not_stopped"
        point.message = (f"exit 0 but restitution up to {e.max():.4g} (phases "
                         f"{', '.join(f'{x:.3g}' for x in e)}) vs ODE {e_ode:.4f}")
    return point


def run_creep_point(case, dt, engine, run_dir, settings, ode):
    body, gamma_n = case.params["body"], case.params["gamma_n"]
    (d1, d2), m_eff, sigma, fixed = creep_bodies(body)
    steps = max(1, int(round(settings.creep_time / dt)))
    dt_used = settings.creep_time / steps           # T is exact at every dt
    point = RunPoint(case.name, dt, dt_used, run_dir=str(run_dir))
    x0, y0 = 0.5 * BOX_X, 0.5 * ROW
    if fixed:
        atoms = [dict(id=1, type=1, d=d1, x=x0 - sigma, y=y0),
                 dict(id=2, type=2, d=d2, x=x0, y=y0)]
    else:
        m1, m2 = d1 * d1, d2 * d2                   # centre of mass at x0, at rest
        atoms = [dict(id=1, type=1, d=d1, x=x0 - sigma * m2 / (m1 + m2), y=y0),
                 dict(id=2, type=1, d=d2, x=x0 + sigma * m1 / (m1 + m2), y=y0)]
    res, state = run_bodies(case, dt_used, steps, atoms, (0.0, BOX_X, 0.0, ROW), engine,
                            run_dir, settings, (gamma_n, 0.0, 0.0))
    point.wall_time = res.wall_time
    classify(point, res, engine)
    if point.exit_code != 0:
        return point
    if state is None or len(state["x"]) != 2:
        point.status, point.stop_reason, point.message = "diverged", "not_stopped", \
            "exit 0 but no final state"
        return point
    r = state["x"][1] - state["x"][0]
    r -= BOX_X * np.round(r / BOX_X)
    r_ode, v_ode = ode
    point.error = float(abs(r - r_ode) / sigma) if np.isfinite(r) else float("inf")
    point.error2 = float(abs(state["vx"][1] - state["vx"][0] - v_ode))
    if not point.error < 0.1:
        point.status, point.stop_reason = "diverged", "not_stopped"
        point.message = (f"exit 0 but the contact is at r = {r:.6g} instead of "
                         f"{r_ode:.6g} (the engine did not stop a diverging contact)")
    return point


# ------------------------------------------------------------------------------------------
# a case: ladder, reference, refinement, predictions


@dataclass
class CaseResult:
    case: Case
    points: list
    dt_stable: float = float("nan")       # largest stable dt with every smaller one stable
    dt_unstable: float = float("nan")     # smallest unstable dt above it
    error_at_0005: float = float("nan")
    status_at_0005: str = ""
    safe_dt: float = float("nan")
    order: float = float("nan")           # log-log slope of the error below SAFETY dt_stable
    predictions: dict = field(default_factory=dict)
    reference: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    ref_point: object = None


class CaseRunner:
    """Runs one case on one engine into out/CASE."""

    def __init__(self, case, engine, out, settings, jobs=1, dts=None, log=print):
        self.case, self.engine, self.settings, self.jobs = case, engine, settings, jobs
        self.dir = Path(out) / case.name
        self.dts = tuple(sorted(dts or case.dts))
        self.log = log
        self.ref_frames = None
        self.extra = {}
        self.points = []

    def run_dir(self, dt):
        return self.dir / f"dt_{dt:.6g}"

    # -- per kind
    def prepare(self):
        c, s = self.case, self.settings
        if c.kind == "scene":
            dt_ref = min(self.dts) / 2.0
            point, frames = run_scene_point(c, dt_ref, self.engine, self.dir / "reference", s)
            point.role = "reference"
            self.extra["reference_point"] = point
            if not point.stable:
                self.log(f"  {c.name}: reference run at dt {dt_ref:g} did not finish: "
                         f"{point.message}")
            self.ref_frames = frames
        elif c.kind == "impact":
            ode = normal_ode()
            sigma = 0.5 * (1.0 + D_BASE)
            e, t = ode.restitution(c.params["v"], sigma, 1.0, 1.0, 5.0)
            e2, _ = ode.restitution(c.params["v"], sigma, 1.0, 1.0, 5.0, method="Radau")
            if abs(e - e2) > 1e-8:
                raise RuntimeError(f"ODE solvers disagree for {c.name}: {e} vs {e2}")
            self.extra.update(e_ode=e, t_contact=t)
        elif c.kind == "creep":
            (_, _), m_eff, sigma, _ = creep_bodies(c.params["body"])
            self.extra["ode"] = creep_ode(sigma, sigma, m_eff, c.params["gamma_n"],
                                            s.creep_time)

    def run_point(self, dt, refined=False):
        c, s, rd = self.case, self.settings, self.run_dir(dt)
        if c.kind == "scene":
            point, frames = run_scene_point(c, dt, self.engine, rd, s)
            if point.stable and self.ref_frames is not None:
                k = COMPARED_FRAME
                if k < len(frames) and k < len(self.ref_frames):
                    point.error, point.error2 = trajectory_difference(frames, self.ref_frames, k)
        elif c.kind == "energy":
            point, _ = run_energy_point(c, dt, self.engine, rd, s)
        elif c.kind == "impact":
            point = run_impact_point(c, dt, self.engine, rd, s, self.extra["e_ode"],
                                     self.extra["t_contact"])
        else:
            point = run_creep_point(c, dt, self.engine, rd, s, self.extra["ode"])
        point.role = "bisection" if refined else "ladder"
        if not point.stable and point.summary_claims_success:
            self.log(f"  WARNING {c.name} dt {dt:g}: the run stopped ({point.message}) but "
                     f"{rd}/summary.json claims success")
        return point

    def run(self):
        self.dir.mkdir(parents=True, exist_ok=True)
        self.prepare()
        if self.jobs > 1:
            with ThreadPoolExecutor(self.jobs) as pool:
                self.points = list(pool.map(self.run_point, self.dts))
        else:
            self.points = [self.run_point(dt) for dt in self.dts]
        self.refine()
        return self.finish()

    def bracket(self):
        """(largest stable dt with every smaller tried dt stable, smallest unstable dt above
        it); runs that failed for another reason (error, timeout) say nothing either way."""
        pts = sorted((p for p in self.points
                      if p.status in ("ok", "unstable", "diverged", "crashed")),
                     key=lambda p: p.dt_used)
        stable = float("nan")
        for p in pts:
            if not p.stable:
                return stable, p.dt_used
            stable = p.dt_used
        return stable, float("nan")

    def refine(self):
        for _ in range(self.settings.refine):
            lo, hi = self.bracket()
            if not (math.isfinite(lo) and math.isfinite(hi)):
                return
            dt = math.sqrt(lo * hi)
            used = self.dt_used(dt)
            if any(abs(q.dt_used - used) <= 1e-12 * used for q in self.points):
                return                      # the rounding of dt gives a step already run
            self.points.append(self.run_point(dt, refined=True))

    def dt_used(self, dt):
        """The step a requested dt becomes (as run_*_point computes it)."""
        kind = self.case.kind
        if kind in ("scene", "energy"):
            return scene_dt_used(float(self.case.params.get("f", 0.5)), dt)[0]
        if kind == "creep":
            return self.settings.creep_time / max(1, int(round(self.settings.creep_time / dt)))
        return dt

    def finish(self):
        c = self.case
        pts = sorted(self.points, key=lambda p: p.dt_used)
        r = CaseResult(c, pts)
        r.dt_stable, r.dt_unstable = self.bracket()
        at = [p for p in pts if abs(p.dt - 0.005) < 1e-12 and p.role == "ladder"]
        if at:
            r.error_at_0005, r.status_at_0005 = at[0].error, at[0].status
        ok = [p for p in pts if p.stable and np.isfinite(p.error) and
              (not math.isfinite(r.dt_stable) or p.dt_used <= r.dt_stable * (1 + 1e-12))]
        safe = [p for p in ok if p.error <= c.tolerance and
                p.dt_used <= SAFETY * r.dt_stable * (1 + 1e-9)]
        if safe:
            r.safe_dt = max(p.dt_used for p in safe)
        fit = [p for p in ok if p.dt_used <= SAFETY * r.dt_stable * (1 + 1e-9) and p.error > 0]
        if math.isnan(r.dt_stable):
            fit = []
        if len(fit) >= 2:
            r.order = float(np.polyfit(np.log([p.dt_used for p in fit]),
                                       np.log([p.error for p in fit]), 1)[0])
        r.predictions = self.predictions()
        if "reference_point" in self.extra:
            r.ref_point = self.extra["reference_point"]
            r.reference = asdict(r.ref_point)
        for p in pts:
            if not p.stable and p.summary_claims_success:
                r.notes.append(f"dt {p.dt_used:.6g}: run stopped but summary.json claims success")
            if p.status == "diverged":
                r.notes.append(f"dt {p.dt_used:.6g}: engine finished a diverged run: {p.message}")
        return r

    def predictions(self):
        c = self.case
        out = {}
        if c.kind == "creep":
            gamma_n = c.params["gamma_n"]
            _, m_eff, _, _ = creep_bodies(c.params["body"])
            out["two_body"] = 2.0 * m_eff / gamma_n
            out["two_body_at_contact"] = two_body_limit(c.params["body"], gamma_n)
        elif c.kind == "scene":
            gamma_n = float(c.params.get("gamma_n", 5.0))
            out["two_body_pair"] = 2.0 * M_EFF_NOMINAL["pair"] / gamma_n
            out["two_body_base"] = 2.0 * M_EFF_NOMINAL["base"] / gamma_n
            if self.ref_frames:
                limits = []
                for step, fr in self.ref_frames:
                    lam_d, lam_k = network_rates(fr, WIDTH, gamma_n)
                    limits.append((linear_limit(lam_d, lam_k), step, lam_d, lam_k))
                best = min(limits)
                out["network"] = best[0]
                out["network_step"] = best[1]
                out["network_lambda_D"] = best[2]
                out["network_lambda_K"] = best[3]
                out["network_initial"] = limits[0][0]
                out["network_max"] = max(limits)[0]
        return out


# ------------------------------------------------------------------------------------------
# output


CSV_FIELDS = ("case", "dt", "dt_used", "status", "exit_code", "stop_reason", "message",
              "error", "error2", "wall_time", "summary_claims_success", "role")


def write_case_csv(result, path):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(CSV_FIELDS)
        for p in result.points + ([result.ref_point] if result.ref_point else []):
            w.writerow([p.case, f"{p.dt:.8g}", f"{p.dt_used:.10g}", p.status, p.exit_code,
                        p.stop_reason, p.message, f"{p.error:.6e}", f"{p.error2:.6e}",
                        f"{p.wall_time:.3f}", int(p.summary_claims_success), p.role])


def read_case_csv(path):
    """The rows of a case CSV as dicts with numbers converted."""
    rows = []
    with open(path, newline="") as fh:
        for row in csv.DictReader(fh):
            for k in ("dt", "dt_used", "error", "error2", "wall_time"):
                row[k] = float(row[k])
            for k in ("exit_code", "summary_claims_success"):
                row[k] = int(row[k])
            rows.append(row)
    return rows


def plot_case(result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    c = result.case
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    ok = [p for p in result.points if p.stable and np.isfinite(p.error) and p.error > 0]
    bad = [p for p in result.points if not p.stable]
    if ok:
        ax.loglog([p.dt_used for p in ok], [p.error for p in ok], "o-", color="C0", ms=4,
                  label="stable")
        ref = [p for p in ok if p.role == "bisection"]
        if ref:
            ax.loglog([p.dt_used for p in ref], [p.error for p in ref], "s", color="C0", ms=6,
                      mfc="none", label="bisection")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ytop = max([p.error for p in ok] + [c.tolerance]) * 3.0
    ybot = min([p.error for p in ok] + [c.tolerance]) / 3.0
    stopped = [p for p in bad if p.status == "unstable"]
    garbage = [p for p in bad if p.status in ("diverged", "crashed")]
    other = [p for p in bad if p.status in ("error", "timeout")]
    for pts, mark, colour, label in ((stopped, "x", "C3", "stopped by the engine"),
                                     (garbage, "^", "C1", "not stopped: garbage / crash"),
                                     (other, "s", "0.5", "failed otherwise")):
        if pts:
            ax.plot([p.dt_used for p in pts], [ytop] * len(pts), mark, color=colour, ms=8,
                    mew=2, mfc="none" if mark != "x" else colour, label=label)
    ax.axhline(c.tolerance, color="k", ls=":", lw=1, label=f"tolerance {c.tolerance:g}")
    if math.isfinite(result.dt_stable):
        ax.axvline(result.dt_stable, color="C2", ls="--", lw=1,
                   label=f"largest stable {result.dt_stable:.3g}")
    for key, style in (("two_body", "C1"), ("two_body_pair", "C1"),
                       ("network_initial", "C4"), ("network", "C5")):
        v = result.predictions.get(key)
        if v and math.isfinite(v) and v < 0.1:
            ax.axvline(v, color=style, ls="-.", lw=1, label=f"{key} bound {v:.3g}")
    ax.set_ylim(ybot, ytop * 2.0)
    ax.set_xlabel("dt used (tau)")
    ax.set_ylabel("error")
    ax.set_title(f"{c.name}: {c.description}", fontsize=8)
    ax.text(0.02, 0.02, MEASURE[c.kind], transform=ax.transAxes, fontsize=6)
    ax.legend(fontsize=6, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def fmt(x, spec=".3g"):
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def summary_rows(results):
    rows = []
    for r in results:
        ends = sorted({p.stop_reason for p in r.points if not p.stable and p.stop_reason})
        stable = fmt(r.dt_stable)
        if math.isfinite(r.dt_stable) and not math.isfinite(r.dt_unstable):
            stable = f">={stable}"
        if not math.isfinite(r.dt_stable) and r.points:
            stable = f"<{fmt(min(p.dt_used for p in r.points))}"
        e005 = fmt(r.error_at_0005) if r.status_at_0005 == "ok" else (r.status_at_0005 or "-")
        pred = r.predictions
        if "two_body" in pred:
            p = f"2body {fmt(pred['two_body_at_contact'])}-{fmt(pred['two_body'])}"
        elif "network" in pred:
            p = (f"net {fmt(pred['network_initial'])}/{fmt(pred['network'])} "
                 f"pair {fmt(pred['two_body_pair'])}")
        else:
            p = ""
        rows.append(dict(case=r.case.name, kind=r.case.kind, largest_stable_dt=stable,
                         first_unstable_dt=fmt(r.dt_unstable), error_at_0005=e005,
                         tolerance=f"{r.case.tolerance:g}", safe_dt=fmt(r.safe_dt),
                         order=fmt(r.order, ".2f"), prediction=p,
                         unstable_ended_by=",".join(ends),
                         false_success=sum(1 for q in r.points
                                           if not q.stable and q.summary_claims_success)))
    return rows


def summary_table(results):
    rows = summary_rows(results)
    cols = [("case", 11), ("largest_stable_dt", 9), ("first_unstable_dt", 9),
            ("error_at_0005", 10), ("tolerance", 6), ("safe_dt", 8), ("order", 5),
            ("unstable_ended_by", 15), ("prediction", 30)]
    head = {"case": "case", "largest_stable_dt": "stable<=", "first_unstable_dt": "unstable",
            "error_at_0005": "err@0.005", "tolerance": "tol", "safe_dt": "safe dt",
            "order": "order", "unstable_ended_by": "ended by", "prediction": "predicted limit"}
    lines = [" ".join(f"{head[k]:<{w}s}" for k, w in cols)]
    for row in rows:
        lines.append(" ".join(f"{str(row[k]):<{w}s}" for k, w in cols))
    lines.append("measures: " + "; ".join(f"{k}: {v}" for k, v in MEASURE.items()))
    lines.append(f"safe dt: largest tested dt with error <= tol, every smaller dt stable, and "
                 f"<= {SAFETY} x largest stable dt. order: log-log slope of the error there.")
    lines.append("predicted limit: 2body = two-body damping bound with the stiffness at contact"
                 " - 2 m_eff/gamma_n; net = contact-network linear bound at t = 0 / smallest"
                 " over the run; pair = 2 x 0.45/gamma_n")
    bad = [r for r in rows if r["false_success"]]
    for r in bad:
        lines.append(f"ENGINE DEFECT: {r['case']}: {r['false_success']} stopped run(s) left a "
                     f"summary.json claiming success")
    for r in results:
        for p in r.points:
            if p.status == "diverged":
                lines.append(f"NOT STOPPED: {r.case.name} dt {p.dt_used:.4g}: {p.message}")
            elif p.status == "crashed":
                lines.append(f"CRASHED: {r.case.name} dt {p.dt_used:.4g}: {p.message} "
                             f"(in {p.run_dir})")
    return "\n".join(lines)


def write_outputs(results, out, engine, settings, wall):
    out = Path(out)
    for r in results:
        write_case_csv(r, out / r.case.name / f"{r.case.name}.csv")
        plot_case(r, out / r.case.name / f"{r.case.name}.png")
    rows = summary_rows(results)
    with open(out / "summary.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    js = dict(engine=engine, settings=asdict(settings), wall_time=wall, cases=[])
    for r in results:
        js["cases"].append(dict(
            name=r.case.name, kind=r.case.kind, description=r.case.description,
            params=r.case.params, measure=MEASURE[r.case.kind], tolerance=r.case.tolerance,
            dt_stable=_num(r.dt_stable), dt_unstable=_num(r.dt_unstable),
            error_at_0005=_num(r.error_at_0005), safe_dt=_num(r.safe_dt), order=_num(r.order),
            predictions={k: _num(v) for k, v in r.predictions.items()},
            reference=r.reference, notes=r.notes,
            points=[{k: _num(v) for k, v in asdict(p).items()} for p in r.points]))
    (out / "summary.json").write_text(json.dumps(js, indent=1))
    (out / "summary.txt").write_text(summary_table(results) + "\n")


def _num(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


# ------------------------------------------------------------------------------------------
# command line


def positive_float(text):
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number")
    if not (math.isfinite(x) and x > 0.0):
        raise argparse.ArgumentTypeError(f"{text!r}: a time step must be a finite number > 0")
    return x


def non_negative_int(text):
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer")
    if n < 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be >= 0")
    return n


def positive_int(text):
    n = non_negative_int(text)
    if n < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be >= 1")
    return n


def add_parser(sub):
    p = sub.add_parser(
        "stability", help="largest stable time step per regime, and the error growth before it",
        description="Runs each case at increasing dt (then bisects the stability limit) and "
                    "reports the largest stable dt, the error at dt = 0.005 and a safe dt. "
                    "Cases: " + ", ".join(c.name for c in CASES) + ".")
    p.add_argument("--cases", nargs="+", metavar="CASE", choices=[c.name for c in CASES] + ["all"],
                   help=f"cases to run (default: all; with --quick: {' '.join(QUICK_CASES)})")
    p.add_argument("--engine", choices=ENGINES, default="launcher")
    p.add_argument("--out", default="runs/stability", help="output directory")
    p.add_argument("--quick", action="store_true",
                   help="shorter runs, fewer phases and bisection steps, fewer cases (~1 min)")
    p.add_argument("--dts", nargs="+", type=positive_float, metavar="DT",
                   help="dt ladder for every case (default: per case, 0.00125 ... 0.04)")
    p.add_argument("--refine", type=non_negative_int, default=None,
                   help="bisection steps on the stability limit (default 4; --quick 3)")
    p.add_argument("--jobs", type=positive_int, default=1, help="runs side by side (default 1)")
    p.add_argument("--list", action="store_true", help="list the cases and exit")
    p.set_defaults(run=run)


def run(args):
    if args.list:
        for c in CASES:
            print(f"{c.name:12s} {c.kind:7s} {c.description}")
        return 0
    ok, why = engine_available(args.engine)
    if not ok:
        print(f"stability: engine {args.engine} is unavailable: {why}", file=sys.stderr)
        return 1
    settings = QUICK if args.quick else FULL
    if args.refine is not None:
        settings = Settings(**{**asdict(settings), "refine": args.refine})
    names = args.cases or (list(QUICK_CASES) if args.quick else ["all"])
    if "all" in names:
        names = [c.name for c in CASES]
    cases = [CASE_BY_NAME[n] for n in dict.fromkeys(names)]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"stability suite: {len(cases)} cases on the {args.engine} engine "
          f"({'quick' if args.quick else 'full'}) into {out}", flush=True)
    start = time.time()
    results = run_suite(cases, args.engine, out, settings, jobs=args.jobs, dts=args.dts)
    wall = time.time() - start
    write_outputs(results, out, args.engine, settings, wall)
    print()
    print(summary_table(results))
    print(f"\nwall time {wall:.0f} s; per case CSV and plot in {out}/CASE/, "
          f"tables in {out}/summary.csv, summary.json, summary.txt")
    return 0


def run_suite(cases, engine, out, settings, jobs=1, dts=None, log=None):
    log = log or (lambda m: print(m, flush=True))
    results = []
    for c in cases:
        t0 = time.time()
        r = CaseRunner(c, engine, out, settings, jobs=jobs, dts=dts, log=log).run()
        results.append(r)
        log(f"  {c.name:12s} stable <= {fmt(r.dt_stable)}  unstable {fmt(r.dt_unstable)}  "
            f"err(0.005) {fmt(r.error_at_0005)}  ({time.time() - t0:.1f} s)")
    return results
