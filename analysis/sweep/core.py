# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The sweep itself: its points (the Cartesian product of the grid, each with its directory), its
definition as sweep.json records it, the cost of its points and their timeouts, the retry of a
stiff point at a smaller step, and the plan of a run: which points are finished (their markers)
and which run, longest first. Every backend (local, partitions, slurm) runs the points this
module plans; this module knows none of them."""

import itertools
import re
import sys
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from analysis import cost, engines, parameters
from analysis.sweep import grid, store

# A point that stops with [step_limit] may run again at half the step, up to RETRIES times, when
# the user allows it (sweep --retry-step-limit; reproduce unless --no-retry-step-limit).
RETRIES = 2


@dataclass
class Point:
    index: int
    params: dict  # grid values then fixed values, canonical strings
    name: str  # directory name under points/


@dataclass
class Sweep:
    out: Path
    engine: engines.Engine
    ranks: int
    grid: list  # [(name, [values])]
    fixed: list  # [(name, value)]
    points: list = field(default_factory=list)

    def definition(self) -> dict:
        """What sweep.json records and a rerun must match ("np": the ranks per point)."""
        return {
            "engine": self.engine.name,
            "np": self.ranks,
            "grid": [[n, list(v)] for n, v in self.grid],
            "set": [[n, v] for n, v in self.fixed],
        }

    @classmethod
    def load(cls, out: Path) -> "Sweep":
        """The Sweep recorded in out/sweep.json (the inverse of definition())."""
        meta = store.read_json(out / "sweep.json")
        if meta is None:
            raise RuntimeError(f"{out / 'sweep.json'} is missing or unreadable")
        d = meta["definition"]
        sweep = cls(
            out,
            engines.get(d["engine"]),
            d["np"],
            [(n, v) for n, v in d["grid"]],
            [(n, v) for n, v in d["set"]],
        )
        sweep.make_points()
        return sweep

    @property
    def param_names(self):
        return [n for n, _ in self.grid] + [n for n, _ in self.fixed]

    def make_points(self):
        names = [n for n, _ in self.grid]
        self.points = []
        for i, combo in enumerate(itertools.product(*[v for _, v in self.grid])):
            params = dict(zip(names, combo))
            params.update(dict(self.fixed))
            label = "".join(
                f"_{n}{re.sub(r'[^A-Za-z0-9.+-]', '', v)}" for n, v in zip(names, combo)
            )
            self.points.append(Point(i, params, f"p{i:04d}{label}"[:100]))
        return self.points

    def point_dir(self, p: Point) -> Path:
        return store.point_dir(self.out, p)

    def table(self, **kw) -> store.Table:
        """An empty store.Table of this sweep (kw: its tables and stamp)."""
        return store.Table(self.out, self.points, self.param_names, **kw)

    def values(self, p: Point, run_params=None) -> dict:
        """Every deck variable of the point: its parameters (and those of one run of it, a retry
        at a smaller dt) over the deck's defaults."""
        return {**parameters.defaults(), **p.params, **(run_params or {})}

    def estimate(self, p: Point, rate=None, run_params=None) -> float:
        """Estimated wall time of the point (of one run of it) in seconds (analysis/cost.py)."""
        return cost.seconds(self.values(p, run_params), self.engine, self.ranks, rate)

    def dt_of(self, p: Point, run_params=None) -> str:
        """The time step one run of the point asks for, in canonical form."""
        return grid.canonical(parameters.SPECS["dt"], str(self.values(p, run_params)["dt"]))

    def timeouts(self, points, rate=None, given=None) -> dict:
        """{point index: seconds} the points may run: `given` (--timeout) for every point, else
        the cost model's timeout of each point's estimate."""
        return {
            p.index: given if given is not None else cost.timeout(self.estimate(p, rate))
            for p in points
        }

    def retry_params(self, p: Point, rec: dict):
        """The run parameters of the next run of a point whose last run ended as rec, a retry at
        half that run's dt: only after a [step_limit] stop, fewer than RETRIES retries so far, and
        when the engines take the smaller step (grid.check_point); else None."""
        if rec["status"] != "failed" or rec.get("ending", {}).get("kind") != "step_limit":
            return None
        tried = rec.get("retries", [])
        if len(tried) >= RETRIES:
            return None
        dt = float(self.dt_of(p, rec.get("run_params")))
        run_params = {"dt": grid.canonical(parameters.SPECS["dt"], repr(dt / 2))}
        try:
            grid.check_point({**p.params, **run_params})
        except grid.UsageError:
            return None
        return run_params

    def longest_first(self, points, rate=None) -> list:
        """The points by estimated cost, longest first (grid order among equal costs): the
        longest ones no longer start last, when the others are done and cores sit idle."""
        return sorted(points, key=lambda p: -self.estimate(p, rate))

    def measured_rate(self, records) -> float:
        """Steady-state grain-steps per second per rank measured on this sweep's finished points
        (cost.measured_rate), or None."""
        pts = {p.index: p for p in self.points}
        return cost.measured_rate(
            [
                (self.values(pts[i], r.get("run_params")), self.ranks, r.get("wall_time"))
                for i, r in records.items()
                if r["status"] == "ok" and i in pts
            ],
            self.engine,
        )


def build_sweep(out, engine: engines.Engine, grid_items, set_items=(), ranks=1) -> Sweep:
    """The sweep of grid_items [(name, START:STOP:STEP or a comma list)] and set_items [(name,
    value)] on an engine into out, every value checked (UsageError on any problem; creates
    nothing)."""
    if ranks < 1:
        raise grid.UsageError("--np must be at least 1")
    if not engine.is_lammps and ranks != 1:
        raise grid.UsageError("--np applies to the LAMMPS engines only")
    grid.check_out(out)
    specs = parameters.SPECS
    grid_items, set_items = list(grid_items), list(set_items)
    names = [n for n, _ in grid_items] + [n for n, _ in set_items]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise grid.UsageError(
            f"variable given more than once (in --grid / --set): {', '.join(dup)}"
        )
    values = [(n, grid.parse_values(specs[n], str(t))) for n, t in grid_items]
    fixed = []
    for n, t in set_items:
        t = str(t)
        if "," in t or ":" in t:
            raise grid.UsageError(f"--set {n}={t}: one value only (ranges and lists go in --grid)")
        fixed.append((n, grid.canonical(specs[n], t)))
    grid.check_engine(engine, names)
    sweep = Sweep(Path(out).resolve(), engine, ranks, values, fixed)
    sweep.make_points()
    defaults = parameters.defaults()
    for point in sweep.points:
        grid.check_point(point.params, defaults)
    return sweep


@contextmanager
def opened(sweep: Sweep, retry_failed=False, retry_step_limit=False, existing=False):
    """The sweep's directory for one run: checked against sweep.json (UsageError if it holds
    another sweep, or with existing=True if it holds none: nothing is created then), locked, the
    definition recorded, the points finished by earlier runs (their markers, or a multi-partition
    job's) in the tables. Yields (table, pending): the store.Table and the points to run, longest
    first: failed ones too with retry_failed, and with retry_step_limit those that stopped with
    [step_limit] and were not retried at a smaller dt yet."""
    out, definition = sweep.out, sweep.definition()
    if existing:
        store.check_is_sweep(out)
    store.check_existing(out, definition)
    out.mkdir(parents=True, exist_ok=True)
    with store.locked(out):
        store.check_existing(out, definition)  # again, under the lock
        store.record_definition(out, definition, len(sweep.points), sweep.engine)
        (out / "points").mkdir(exist_ok=True)
        table = sweep.table()
        pending = []
        for p in sweep.points:
            pdir = sweep.point_dir(p)
            rec = store.load_marker(p, pdir) if pdir.exists() else None
            if rec is None and pdir.exists():
                rec = store.harvest(p, pdir)  # finished by a multi-partition (cluster) job
                if rec is not None:
                    table.record(p, rec)
                    continue
            if rec is not None and rec["status"] == "failed":
                # a stiff point's first run (its retries, if any, ended the same way)
                stiff = retry_step_limit and not rec.get("retries")
                if retry_failed or (stiff and sweep.retry_params(p, rec) is not None):
                    rec = None
            if rec is None:
                pending.append(p)
            else:
                table.records[p.index] = rec
        table.write()
        yield table, sweep.longest_first(pending, sweep.measured_rate(table.records))


def report(sweep: Sweep, table: store.Table, stream=None) -> int:
    """Prints (to stdout by default) how many points are ok, failed and pending, the points run
    again at a smaller dt, the failures, and for each pending point whose run left a summary
    whether that run still lives; the exit status: 1 if any point failed or is left unfinished,
    else 0."""
    stream = stream or sys.stdout
    ok, failed = table.counts()
    pending = len(sweep.points) - ok - failed
    print(
        f"sweep {sweep.out}: {len(sweep.points)} points: {ok} ok, {failed} failed, "
        f"{pending} pending   ({sweep.out / 'results.csv'}, {sweep.out / 'profiles.csv'})",
        file=stream,
    )
    retried = [r for _, r in sorted(table.records.items()) if r.get("retry")]
    if retried:
        print("run again at a smaller dt (results.csv: dt_used, retry):", file=stream)
        for r in retried:
            print(f"  {r['dir']}: {r['retry']}", file=stream)
    fails = [r for i, r in sorted(table.records.items()) if r["status"] != "ok"]
    if fails:
        print("failed points:", file=stream)
        for r in fails:
            print(
                f"  {r['dir']}: {r['reason']}" + (f": {r['error']}" if r.get("error") else ""),
                file=stream,
            )
            print(f"    log: {sweep.out / 'points' / r['dir'] / 'failed.json'}", file=stream)
    states = [
        (p.name, store.run_state(sweep.point_dir(p)))
        for p in sweep.points
        if p.index not in table.records
    ]
    for name, state in states:
        if state:
            print(f"  {name}: {state}", file=stream)
    return 1 if failed or pending else 0
