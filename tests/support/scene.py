# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Helpers for the scene tests: running inputs/in.sawtooth (as is, or with extra output commands
spliced in before its final run) or an engine's scene, the shared short run of the deck, and
independent models of the sawtooth profile of docs/model.md (built from the polyline, not from
the deck) and of the stratified-flow measurement."""

import functools
import math
from pathlib import Path

import numpy as np
import pytest

from analysis import engines, lammps_files, parameters, results

REPO = engines.REPO
INPUTS = engines.INPUTS
DECK = engines.SCENE_DECK
DEFAULTS = parameters.defaults()
RUN_LINE = "run ${nsteps} upto"

# a full-precision snapshot of every atom, written by a deck that stops before the run
STATE_DUMP = (
    "write_dump all custom ${out}/state.dump id type x y radius mass vx vy omegaz "
    "modify sort id format float %.17g\n"
)


# the small scene of the shared `ShortRun` (the fixture short_run of tests/conftest.py) and the
# full-precision dumps spliced into its deck: every grain at every step, the base every BASE_EVERY
# steps
SHORT = dict(
    s=10, h=2, width=30, cycles=6, equilibrate=2, blocks=2, dump_every=100, dump_base="yes"
)
BASE_EVERY = 25

DUMPS = f"""dump pp_grains grains custom 1 ${{out}}/grains.dump id x y xu vx vy fx fy omegaz tqz &
    mass radius
dump_modify pp_grains sort id format float %.17g
dump pp_base base custom {BASE_EVERY} ${{out}}/base.dump id x y vx vy omegaz
dump_modify pp_base sort id format float %.17g
"""


def deck_text(before_run: str = "", after_run: str = "", stop: bool = False) -> str:
    """The text of in.sawtooth with commands inserted just before its final run (and after it);
    with stop=True everything from the run on is dropped (scene set up, nothing integrated)."""
    src = DECK.read_text()
    assert src.count(RUN_LINE) == 1, f"{DECK} no longer has exactly one '{RUN_LINE}'"
    i = src.index(RUN_LINE)
    if stop:
        return src[:i] + before_run
    j = i + len(RUN_LINE)
    return src[:i] + before_run + src[i:j] + "\n" + after_run + src[j:]


def run_scene(cwd, deck=DECK, engine="launcher", np=1, timeout=600, **variables):
    """Runs a scene deck in cwd with -var inputs/out set to absolute paths."""
    cwd = Path(cwd)
    cwd.mkdir(parents=True, exist_ok=True)
    v = {"inputs": str(INPUTS), "out": str(cwd.resolve())}
    v.update({k: str(x) for k, x in variables.items()})
    return engines.get(engine).run_deck(deck, cwd, variables=v, ranks=np, timeout=timeout)


def summary(path) -> dict:
    """The content of a summary file, or of a run directory's summary.json."""
    return results.Summary.load(path).data


# The engines a scene runs on by name: LAMMPS (the launcher; the plugin in the first PLUGIN host)
# and the kernel, and a scene small enough for the checks that need a run, not statistics.
LAMMPS_ENGINES = ("launcher", "plugin")
ENGINES = LAMMPS_ENGINES + ("reference",)
TINY = dict(s=10, h=2, width=20, cycles=4, equilibrate=2, blocks=2)


def needs(engine):
    """Skips the test where the engine is not built."""
    if engines.get(engine).missing():
        pytest.skip(engines.get(engine).missing())


def run_on(engine, out, args=(), **params):
    """One scene run on an engine, the deck's variables as -var (LAMMPS) or options (kernel)."""
    needs(engine)
    return engines.get(engine).run_scene(params, out, timeout=600, args=args)


class ShortRun:
    """inputs/in.sawtooth run once on the SHORT scene (L = 30, s = 10, h = 2: 60 grains, 6 cycles
    of 400 steps) with the DUMPS spliced in before its run; the deck's own trajectory dump is
    switched on too, with the base (-var dump_every 100 -var dump_base yes)."""

    def __init__(self, cwd):
        self.cwd = Path(cwd)
        self.result = run_scene(self.cwd, deck_text(before_run=DUMPS), **SHORT).check()
        self.variables = dict(SHORT)
        self.N = parameters.steps_per_cycle(DEFAULTS["f"], DEFAULTS["dt"])

    @functools.cached_property
    def summary(self):
        return summary(self.cwd)

    @functools.cached_property
    def grains(self):
        return lammps_files.read_dump_frames(self.cwd / "grains.dump")

    @functools.cached_property
    def base(self):
        return lammps_files.read_dump_frames(self.cwd / "base.dump")


def block_stat(values):
    """Mean and standard error (sample std / sqrt(n)) of block values; err nan for one value (no
    estimate: the engines write null)."""
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return None, None
    err = values.std(ddof=1) / math.sqrt(values.size) if values.size > 1 else math.nan
    return values.mean(), err


def intervals(length, spacing=DEFAULTS["base_spacing"]) -> int:
    """docs/model.md: each edge is divided into round(length/spacing) equal intervals (at least one)."""
    return max(1, int(math.floor(length / spacing + 0.5)))


class Profile:
    """The base polyline of docs/model.md over one period [0, L]: tooth k has its valley at x = k w,
    y = 0, its peak at x = k w + gentle w, y = H (mirror: x -> L - x); or the flat line y = 0."""

    def __init__(
        self,
        width=DEFAULTS["width"],
        s=DEFAULTS["s"],
        H=DEFAULTS["tooth_height"],
        gentle=DEFAULTS["gentle"],
        kind="sawtooth",
        mirror=False,
        spacing=DEFAULTS["base_spacing"],
    ):
        self.L, self.s, self.H, self.kind, self.mirror = float(width), int(s), H, kind, mirror
        self.gentle = 0.5 if kind == "symmetric" else gentle
        self.spacing = spacing
        self.w = self.L / self.s
        if kind == "flat":
            self.n_gentle, self.n_steep = intervals(self.L, spacing), 0
            self.total = self.n_gentle
            self.vertices = np.array([[0.0, 0.0], [self.L, 0.0]])
            return
        self.len_gentle = math.hypot(self.gentle * self.w, H)
        self.len_steep = math.hypot((1 - self.gentle) * self.w, H)
        self.n_gentle = intervals(self.len_gentle, spacing)
        self.n_steep = intervals(self.len_steep, spacing)
        self.total = self.s * (self.n_gentle + self.n_steep)
        v = []
        for k in range(self.s):
            v += [[k * self.w, 0.0], [k * self.w + self.gentle * self.w, H]]
        v.append([self.L, 0.0])
        v = np.array(v)
        if mirror:
            v[:, 0] = self.L - v[:, 0]
            v = v[::-1].copy()
        self.vertices = v

    @property
    def per_tooth(self):
        return self.n_gentle + self.n_steep

    def valleys(self):
        x = np.arange(self.s) * self.w
        return np.c_[(self.L - x) % self.L if self.mirror else x, np.zeros(self.s)]

    def peaks(self):
        x = np.arange(self.s) * self.w + self.gentle * self.w
        return np.c_[self.L - x if self.mirror else x, np.full(self.s, self.H)]

    def _project(self, x, y):
        """Distance of points to the polyline and their arc-length coordinate along it."""
        x = np.mod(np.asarray(x, float), self.L)
        p = np.c_[x, np.asarray(y, float)]
        a, b = self.vertices[:-1], self.vertices[1:]
        ab = b - a
        seglen = np.hypot(ab[:, 0], ab[:, 1])
        t = np.einsum("psk,sk->ps", p[:, None, :] - a[None], ab) / seglen**2
        t = np.clip(t, 0.0, 1.0)
        closest = a[None] + t[..., None] * ab[None]
        d = np.hypot(*(p[:, None, :] - closest).transpose(2, 0, 1))
        best = d.argmin(axis=1)
        start = np.r_[0.0, np.cumsum(seglen)][:-1]
        arc = start[best] + t[np.arange(len(x)), best] * seglen[best]
        return d[np.arange(len(x)), best], arc

    def distance(self, x, y):
        return self._project(x, y)[0]

    def arc(self, x, y):
        return self._project(x, y)[1]

    def length(self):
        ab = np.diff(self.vertices, axis=0)
        return float(np.hypot(ab[:, 0], ab[:, 1]).sum())


def periodic_dx(a, b, L):
    d = np.asarray(a) - np.asarray(b)
    return d - L * np.round(d / L)


def postprocess(steps, y, vx, N, equilibrate, cycles, blocks, dz, nlevels, y0=0.0):
    """The stratified-flow measurement of docs/model.md redone from a per-step dump (frames at steps
    0..cycles*N, atoms in a fixed order): level l = floor((y - y0)/dz) at step k N (clamped
    below at 0; l >= nlevels is 'above'), kept for cycle k; vx of steps k N + 1 .. (k+1) N
    accumulated per level; cycles equilibrate..cycles-1 measured, in equal blocks."""
    steps = np.asarray(steps)
    assert np.array_equal(steps, np.arange(cycles * N + 1)), "need every step from 0"
    per_block = (cycles - equilibrate) // blocks
    out = {"overall": [], "v": [], "ncount": [], "above": 0.0, "count": 0.0}
    for b in range(blocks):
        total = count = 0.0
        sums, counts = np.zeros(nlevels), np.zeros(nlevels)
        for k in range(equilibrate + b * per_block, equilibrate + (b + 1) * per_block):
            level = np.floor((y[k * N] - y0) / dz)
            level = np.where(level >= 0, level, 0).astype(int)
            v = vx[k * N + 1 : (k + 1) * N + 1]
            total += v.sum()
            count += v.size
            for l in range(nlevels):
                sel = level == l
                sums[l] += v[:, sel].sum()
                counts[l] += sel.sum() * N
            out["above"] += (level >= nlevels).sum() * N
        out["count"] += count
        out["overall"].append(total / count)
        with np.errstate(invalid="ignore", divide="ignore"):
            out["v"].append(np.where(counts > 0, sums / counts, np.nan))
        out["ncount"].append(counts / (per_block * N))
    out = {k: np.array(v) for k, v in out.items()}
    return out
