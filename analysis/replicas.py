# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A point run as its replicas: their directories, seeds and deck variables, their engine
processes side by side with a control file each, the target rule of analysis/precision.py applied
to all of them as their series grow, and the point's result from their summaries and series. The
sweep's backends and the API run every point through it (a point of one replica without a target
is the plain run of the point's parameters).

Layout: replica 0 runs in the point's directory itself, replica k > 0 in its subdirectory
replicaK; each holds replica.json (its claim: which replica, seed, deck variables, command, who
runs it) and, with a target, the control file `control` that the harness writes `stop` into (the
engine reads it at every block end and ends there, as finished); the point's directory holds
decision.json once the rule has said stop or cap. Every new run of a point starts from a wiped
point directory (the backends prepare it), so every claim there is of this run."""

import json
import math
import os
import socket
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from analysis import engines, parameters, precision, results
from analysis.results import Summary

CLAIM = "replica.json"
CONTROL = "control"
DECISION = "decision.json"  # in the point's directory: the rule's last word (stop or cap)
# seconds between two looks at the replicas' summaries (the rule reads the series only when every
# running replica has reached the length it waits for)
WATCH = 0.5


def replica_dir(pdir: Path, k: int) -> Path:
    return Path(pdir) if k == 0 else Path(pdir) / f"replica{k}"


@dataclass(frozen=True)
class Plan:
    """How the replicas of every point run: `replicas` runs of the protocol's length (fixed), or
    with a target (precision.Target) as the target rule says, each capped at its max_cycles."""

    replicas: int = 1
    target: precision.Target = None

    @property
    def plain(self) -> bool:
        """One run of the protocol: the point as it always ran."""
        return self.replicas == 1 and self.target is None

    @property
    def initial(self) -> int:
        return self.target.replicas if self.target else self.replicas

    def definition(self) -> dict:
        """What sweep.json records of it ({} for a plain plan: such sweeps record nothing)."""
        if self.plain:
            return {}
        if self.target is None:
            return {"replicas": self.replicas}
        t = self.target
        return {
            "target": {
                "error": t.error,
                "level_error": t.level_error,
                "max_cycles": t.max_cycles,
                "replicas": t.replicas,
                "max_replicas": t.max_replicas,
                "min_measured": t.min_measured,
            }
        }

    @classmethod
    def from_definition(cls, d: dict) -> "Plan":
        if "target" in d:
            return cls(target=precision.Target(**d["target"]))
        return cls(replicas=d.get("replicas", 1))


def floor(values: dict) -> int:
    """The cycles always discarded: the protocol's own equilibrate (100 at the paper's)."""
    return int(values["equilibrate"])


def run_cycles(values: dict, plan: Plan):
    """(cycles, blocks) of every replica: the protocol's, or with a target its cap, rounded up
    to whole blocks of precision.BLOCK_CYCLES after the protocol's equilibrate (the engine reads
    its control file at every block end)."""
    if plan.target is None:
        return int(values["cycles"]), int(values["blocks"])
    eq = floor(values)
    blocks = math.ceil((plan.target.max_cycles - eq) / precision.BLOCK_CYCLES)
    return eq + blocks * precision.BLOCK_CYCLES, blocks


def check(values: dict, plan: Plan, engine: engines.Engine):
    """ValueError unless the plan can run at these deck values (replicas within their bounds, a
    target its rule can reach)."""
    if plan.plain:
        return
    if plan.replicas < 1 or plan.replicas > precision.MAX_REPLICAS:
        raise ValueError(
            f"--replicas {plan.replicas}: must be between 1 and {precision.MAX_REPLICAS}"
        )
    if plan.target is not None:
        precision.check(plan.target, floor(values))


def replica_params(params: dict, values: dict, pdir: Path, k: int, plan: Plan) -> dict:
    """The deck variables of replica k of a point: the point's own (params, over the deck's
    defaults in values), its seed (replica 0 keeps the point's, precision.replica_seed), and with
    a target the cap's cycles and blocks and its control file."""
    out = dict(params)
    if k:
        out["seed"] = precision.replica_seed(int(values["seed"]), k)
    if plan.target is not None:
        cycles, blocks = run_cycles(values, plan)
        out.update(cycles=cycles, blocks=blocks, control=str(replica_dir(pdir, k) / CONTROL))
    return out


def replica_command(engine, params, pdir, k, plan, ranks=1, mpi=None) -> list:
    """The engine command of replica k of a point (params: its deck variables), its screen output
    off (the log has it), into its directory."""
    values = {**parameters.defaults(), **params}
    run = replica_params(params, values, pdir, k, plan)
    return engine.scene_command(run, replica_dir(pdir, k), ranks, mpi=mpi, screen=False)


def seed_of(values: dict, k: int) -> int:
    return precision.replica_seed(int(values["seed"]), k)


def claims(pdir: Path) -> dict:
    """{k: claim} of the replicas of a point directory, in replica order."""
    found = {}
    for d in [Path(pdir)] + list(Path(pdir).glob("replica[0-9]*")):
        k = 0 if d == Path(pdir) else d.name[len("replica") :]
        if isinstance(k, str) and not k.isdigit():
            continue
        try:
            found[int(k)] = json.loads((d / CLAIM).read_text())
        except (OSError, ValueError):
            continue
    return dict(sorted(found.items()))


def claim(pdir: Path, k: int, info: dict) -> bool:
    """Takes replica k of the point for this process (False if another one has it): its claim
    file is created exclusively, so that two Slurm tasks adding a replica take different ones."""
    rdir = replica_dir(pdir, k)
    rdir.mkdir(parents=True, exist_ok=True)
    try:
        fd = os.open(rdir / CLAIM, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
    except FileExistsError:
        return False
    with os.fdopen(fd, "w") as f:
        json.dump(info, f, indent=1)
        f.write("\n")
        f.flush()
        os.fsync(f.fileno())
    return True


def release(pdir: Path, k: int):
    """Removes replica k's claim and control file (its own run's files the engine's clean start
    removes): the replica is run anew."""
    for name in (CLAIM, CONTROL):
        try:
            (replica_dir(pdir, k) / name).unlink()
        except FileNotFoundError:
            pass


@dataclass
class Replica:
    k: int
    dir: Path
    seed: int
    command: list
    proc: object = None
    started: float = None
    limit: float = None
    ending: engines.Ending = None  # how this process's run ended (None: running or not ours)


class Failed(Exception):
    """A replica did not finish: its directory, the sweep's reason, its return code, its ending
    and wall time; the point fails with it."""

    def __init__(self, rdir, reason, returncode=None, ending=None, wall_time=None):
        super().__init__(reason)
        self.rdir, self.reason, self.returncode = rdir, reason, returncode
        self.ending, self.wall_time = ending, wall_time


class PointRun:
    """The replicas of one point that this process runs: all of them (a local sweep, the API), or
    in a Slurm array task the one it was given and those it adds. Each replica is its own engine
    process in its directory (at most `slots` at once here; None: all). With a target, the rule
    (precision.decide) looks at every replica of the point on disk, whoever runs it, and writes
    `stop` into their control files once the error is reached, or claims more replicas.

    poll() until it returns True; then result() is the point's measured record (or raises
    Failed), or None when replicas of the point still run elsewhere (another task writes it).
    With launch=False it only watches replicas that others run (a multi-partition job) and
    applies the rule to them, adding none."""

    def __init__(
        self,
        engine: engines.Engine,
        params: dict,
        pdir: Path,
        plan: Plan,
        ranks=1,
        mpi=None,
        slots=None,
        timeout=None,
        owner=None,
        wanted=None,
        launch=True,
    ):
        self.engine, self.params, self.pdir, self.plan = engine, dict(params), Path(pdir), plan
        self.values = {**parameters.defaults(), **self.params}
        self.ranks, self.mpi, self.slots, self.timeout = ranks, mpi, slots, timeout
        self.owner = owner or f"{socket.gethostname()}:{os.getpid()}"
        self.wanted = list(range(plan.initial)) if wanted is None else list(wanted)
        self.launch = launch
        self.mine = {}  # k -> Replica claimed by this process
        self.queue = []  # claimed, not started (no free slot)
        self.look = plan.target.min_cycles(floor(self.values)) if plan.target else None
        self.decision = None
        self.last_watch = 0.0
        self.t0 = time.time()
        self.failure = None

    # -- starting --------------------------------------------------------------------------

    def command(self, k: int) -> list:
        return replica_command(
            self.engine, self.params, self.pdir, k, self.plan, self.ranks, self.mpi
        )

    def start(self):
        """Claims and starts this process's first replicas, those not claimed already (the
        backends wipe a point's directory before its first run, so a claim there is of this run:
        in a Slurm job, a sibling task's rule may have added the replica before this task
        started)."""
        for k in self.wanted:
            self._claim(k)
        self._fill()

    def _claim(self, k: int) -> bool:
        cmd = self.command(k)
        info = {
            "replica": k,
            "seed": seed_of(self.values, k),
            "params": replica_params(self.params, self.values, self.pdir, k, self.plan),
            "command": cmd,
            "owner": self.owner,
            "claimed": time.strftime("%Y-%m-%dT%H:%M:%S"),
        }
        if not claim(self.pdir, k, info):
            return False
        rep = Replica(k, replica_dir(self.pdir, k), info["seed"], cmd, limit=self.timeout)
        self.mine[k] = rep
        self.queue.append(rep)
        return True

    def _fill(self):
        while self.queue and (self.slots is None or self.running() < self.slots):
            rep = self.queue.pop(0)
            rep.proc = engines.start(rep.command, rep.dir, rep.dir / "output.txt")
            rep.started = time.time()

    def running(self) -> int:
        """Engine processes of this point running here."""
        return sum(1 for r in self.mine.values() if r.proc is not None and r.ending is None)

    # -- watching --------------------------------------------------------------------------

    def poll(self) -> bool:
        """Looks at this process's replicas (ended? over their time limit?), applies the target
        rule when due, starts queued replicas; True once nothing of this point runs here."""
        now = time.time()
        for rep in self.mine.values():
            if rep.proc is None or rep.ending is not None:
                continue
            rc = rep.proc.poll()
            if rc is None:
                if rep.limit is not None and now - rep.started > rep.limit:
                    engines.stop(rep.proc)
                    rep.ending = engines.classify(rep.proc.returncode, "", timed_out=True)
                    self._fail(rep, f"timeout after {rep.limit:g} s", rep.proc.returncode)
                continue
            rep.ending = self._ending(rep, rc)
            if not rep.ending.ok:
                self._fail(rep, f"exit status {rc}", rc)
        if self.failure is not None:
            self.stop()
            return True
        if self.plan.target is not None and now - self.last_watch >= WATCH:
            self.last_watch = now
            self._watch()
        self._fill()
        return not self.queue and self.running() == 0 and self._settled()

    def _ending(self, rep, rc) -> engines.Ending:
        pdir_run = engines.Run(rc, "\n".join(_tail(rep.dir / "output.txt")), "", rep.dir)
        return pdir_run.ending

    def _fail(self, rep, reason, rc):
        if self.failure is None:
            wall = time.time() - rep.started if rep.started else None
            self.failure = Failed(rep.dir, reason, rc, rep.ending, wall)

    def _state(self):
        """(claims, summaries, ended) of every replica of the point."""
        found = claims(self.pdir)
        summaries, ended = {}, {}
        for k in found:
            rdir = replica_dir(self.pdir, k)
            mine = self.mine.get(k)
            try:
                s = Summary.load(rdir)
            except ValueError:
                s = None
            summaries[k] = s
            if mine is not None and mine.proc is not None:
                ended[k] = mine.ending is not None
            elif mine is not None:
                ended[k] = False  # queued here
            else:
                ended[k] = s is not None and s.status != "running"
        return found, summaries, ended

    def _settled(self) -> bool:
        """No further replica is due from this process: without a target always; with one, once
        the rule has said stop or cap, or the point's other replicas run elsewhere."""
        if self.plan.target is None or final_decision(self.pdir) or not self.launch:
            return True
        self._watch(final=True)
        return self.decision is None or self.decision.action != "add"

    def _watch(self, final=False):
        """The target rule, when every running replica has reached the length it waits for (or
        `final`: this process has nothing left running): stop the replicas, or claim more. Once
        it has said stop or cap (decision.json) that stands: the replicas still running are
        stopped, none is added."""
        found, summaries, ended = self._state()
        if not found:
            return
        if final_decision(self.pdir):
            for k in found:
                if not ended[k]:
                    write_stop(replica_dir(self.pdir, k))
            return
        lengths = {k: cycles_run(s) for k, s in summaries.items()}
        due = all(ended[k] or lengths[k] >= self.look for k in found)
        if not (due or final):
            self._unblock(found, summaries, lengths)
            return
        try:
            point = estimate(self.pdir, self.values, found, summaries)
        except ValueError:
            return
        decision = precision.decide(
            point, [ended[k] for k in found], self.plan.target, floor(self.values)
        )
        self.decision = decision
        self.look = decision.look or self.look
        if decision.action in ("stop", "cap"):
            judged = {str(k): run.cycles for k, run in zip(found, point.runs)}
            write_json(
                self.pdir / DECISION,
                {"action": decision.action, "reason": decision.reason, "lengths": judged},
            )
            for k in found:
                if not ended[k]:
                    write_stop(replica_dir(self.pdir, k))
        elif decision.action == "add" and self.launch:
            free = math.inf if self.slots is None else self.slots - self.running() - len(self.queue)
            for k in range(decision.replicas):
                if free <= 0:
                    break
                if k not in found and self._claim(k):
                    free -= 1
            self._fill()
            self._unblock(claims(self.pdir), summaries, lengths, decision.replicas)

    def _unblock(self, found, summaries, lengths, wanted=None):
        """Ends this process's replicas at the length the rule waits for when siblings of them
        have not started (a Slurm array task whose siblings wait for a free node, or fewer than
        the first replicas claimed) and this process has no slot to start them: waiting for them
        would run these to their cap unjudged. Ended, the replicas keep the length the rule can
        judge; it then adds replicas where it would have continued them (precision.decide).
        wanted: the replicas the rule asks for (default: the first ones)."""
        mine = [r for r in self.mine.values() if r.proc is not None and r.ending is None]
        judged = max(self.look, self.plan.target.min_cycles(floor(self.values)))
        if not mine or any(lengths.get(r.k, 0) < judged for r in mine):
            return
        free = self.slots is None or self.running() + len(self.queue) < self.slots
        unstarted = [k for k in found if summaries.get(k) is None and k not in self.mine]
        missing = len(found) < (wanted or self.plan.target.replicas)
        if (unstarted or missing) and not free:
            for r in mine:
                write_stop(r.dir)

    def stop(self):
        for rep in self.mine.values():
            if rep.proc is not None:
                engines.stop(rep.proc)
        self.queue.clear()

    # -- the result ------------------------------------------------------------------------

    def result(self):
        """The point's measured record once every replica has ended (None while
        some run elsewhere); raises Failed when a replica here did not finish."""
        if self.failure is not None:
            raise self.failure
        found, summaries, ended = self._state()
        if not all(ended.values()):
            return None
        rec = point_result(self.pdir, self.values, self.plan, found, summaries)
        return {**rec, "wall_time": time.time() - self.t0}


def _tail(path, n=400):
    try:
        with open(path, "rb") as f:
            f.seek(0, 2)
            f.seek(max(0, f.tell() - 200 * n))
            return f.read().decode("utf-8", "replace").splitlines()[-n:]
    except OSError:
        return []


def final_decision(pdir: Path):
    """The rule's last word on a point ({action: stop | cap, reason, lengths: the cycles of each
    replica's series it judged}), None before it."""
    try:
        return json.loads((Path(pdir) / DECISION).read_text())
    except (OSError, ValueError):
        return None


def write_json(path: Path, data):
    """data as JSON in path, atomically (the other replicas' processes read it)."""
    tmp = path.with_name(f".{path.name}.tmp.{os.getpid()}")
    with open(tmp, "w") as f:
        json.dump(data, f, indent=1)
        f.write("\n")
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def wanted_more(pdir, values, plan: Plan, found) -> bool:
    """Does the target rule, every replica of the point having ended, ask for more of them (and
    has not said its last word)? Then the point is not finished: its added replicas are due."""
    if plan.target is None or final_decision(pdir):
        return False
    summaries = {}
    for k in found:
        try:
            summaries[k] = Summary.load(replica_dir(pdir, k))
        except ValueError:
            summaries[k] = None
    point = estimate(pdir, values, found, summaries)
    ended = [True] * point.replicas
    return precision.decide(point, ended, plan.target, floor(values)).action == "add"


def write_stop(rdir: Path):
    """`stop` into a replica's control file (atomically: the engine reads either nothing or it)."""
    path = Path(rdir) / CONTROL
    tmp = path.with_name(f".{CONTROL}.tmp.{os.getpid()}")
    tmp.write_text("stop\n")
    os.replace(tmp, path)


def cycles_run(summary) -> int:
    """Whole cycles a run has run: the engine's count (cycles_done), else, for a finished run of
    an engine that does not count them, its planned cycles; 0 without a summary."""
    if summary is None:
        return 0
    if summary.cycles_done is not None:
        return summary.cycles_done
    return int(summary.data["cycles"]) if summary.finished else 0


def series_of(summary: Summary):
    """The precision.Series of a run, or None when its engine wrote none."""
    columns = summary.series()
    if columns is None:
        return None
    names = list(columns)
    table = np.stack([columns[c] for c in names], axis=1)
    return precision.Series.from_table(table, names, summary.grains)


def estimate(pdir, values, found, summaries, lengths=None) -> precision.PointEstimate:
    """The point's estimate from the series of its replicas (found: their claims; a replica
    without a summary yet counts with no cycles), each up to lengths[k] cycles where given (the
    lengths the rule judged when it stopped them)."""
    runs = []
    fl = floor(values)
    lengths = lengths or {}
    for k in found:
        s = summaries.get(k)
        series = series_of(s) if s is not None else None
        if series is None:
            runs.append(precision.RunEstimate(0, None, {}, {}, "no series yet"))
            continue
        if str(k) in lengths:
            series = series.head(int(lengths[str(k)]))
        runs.append(precision.run_estimate(series, fl))
    return precision.combine(runs)


LEVEL_FIELDS = ["level", "z", "v", "err", "converged", "count", "density", "blocks_used"]
LEVEL_FIELDS += ["block_v", "block_err"]


def point_result(pdir, values, plan: Plan, found=None, summaries=None) -> dict:
    """The measured record of a point whose replicas have all ended: the honest value and error
    of the overall flow (flow, err) and of each level (as the target rule judged them when it
    stopped the replicas, if it did), whether they converged (reason when not),
    what is doubtful (flag), how it stopped (stopped_by: target, cap, cycles), where its error
    comes from (error_from), its replicas, cycles, discarded start, correlation time, the cycles
    the target error (or precision.REFERENCE_ERROR) needs, the replicas' chi-square, and the
    engine's own block value and error of replica 0 (block_flow, block_err). ValueError naming
    the reason when a replica's summary is no complete result."""
    pdir = Path(pdir)
    found = claims(pdir) if found is None else found
    if not found:
        found = {0: {"replica": 0, "seed": int(values["seed"])}}
    if summaries is None:
        summaries = {}
        for k in found:
            try:
                summaries[k] = Summary.load(replica_dir(pdir, k))
            except ValueError:
                raise ValueError(f"replica {k}: no readable summary.json")
    for k, s in summaries.items():
        if s is None:
            raise ValueError(f"replica {k}: no readable summary.json")
        why = s.incomplete_reason()
        if why:
            raise ValueError(why if k == 0 else f"replica {k}: {why}")
    first = summaries[min(summaries)]
    try:
        block_flow, block_err = first.flow
        engine_levels = first.levels()
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError(f"summary.json lacks {e}")
    has_series = all(s.data.get("series") for s in summaries.values())
    needed_for = plan.target.error if plan.target else precision.REFERENCE_ERROR
    rec = {
        "block_flow": block_flow,
        "block_err": block_err,
        "blocks_done": first.blocks_done,
        "levels_used": first.data.get("levels_used", len(engine_levels)),
        "dt_used": first.protocol["dt_used"],
        "replicas": len(summaries),
        "cycles_used": sum(cycles_run(s) for s in summaries.values()),
        "needed_for": needed_for,
    }
    runs = [
        {
            "replica": k,
            "seed": found[k].get("seed"),
            "dir": str(replica_dir(pdir, k).relative_to(pdir)),
            "cycles": cycles_run(summaries[k]),
            "ended_by": summaries[k].ended_by,
            "wall_time": summaries[k].data.get("wall_time"),
        }
        for k in sorted(summaries)
    ]
    if not has_series:
        reason = "the engine wrote no per-cycle series: the block error of one run"
        rec.update(
            flow=block_flow,
            err=block_err,
            converged=False,
            reason=reason,
            flag="no series",
            stopped_by="cycles",
            error_from="blocks of one run",
            start=None,
            tau=None,
            cycles_needed=None,
            chi2_dof=None,
        )
        levels = [
            {**_level(l), "converged": False, "block_v": l.v, "block_err": l.err}
            for l in engine_levels
        ]
        return {**rec, "levels": levels, "runs": runs}
    last = final_decision(pdir) if plan.target is not None else None
    # the value and error the rule judged: the block each engine ran before it read its control
    # file is run (in cycles_used), not counted
    point = estimate(pdir, values, summaries, summaries, last and last.get("lengths"))
    for run, est in zip(runs, point.runs):
        if est.overall is not None:
            run.update(
                flow=est.overall.mean,
                err=est.overall.error,
                converged=est.overall.converged,
                start=est.overall.start,
                tau=est.overall.tau,
            )
    c = point.overall
    if plan.target is None:
        stopped_by = "cycles"
    elif last is not None:
        stopped_by = "target" if last["action"] == "stop" else "cap"
    else:  # every replica reached its cap before the rule said stop
        met = precision.decide(point, [True] * point.replicas, plan.target, floor(values))
        stopped_by = "target" if met.action == "stop" else "cap"
    why = [last["reason"]] if last is not None and last["action"] == "cap" else []
    why.append(c.reason if c else "; ".join(r.reason for r in point.runs if r.reason))
    rec.update(
        flow=c.value if c else None,
        err=c.error if c else None,
        converged=bool(c and c.converged),
        reason="; ".join(w for w in why if w),
        flag=precision.flag(point, stopped_by),
        stopped_by=stopped_by,
        error_from=point.error_from,
        start=point.start,
        tau=point.tau,
        cycles_needed=point.cycles_needed(needed_for),
        chi2_dof=(c.chi2 / c.dof) if c and c.dof else None,
    )
    levels = []
    for l in engine_levels:
        comb = point.levels.get(l.level)
        levels.append(
            {
                **_level(l),
                "v": comb.value if comb else None,
                "err": comb.error if comb else None,
                "converged": bool(comb and comb.converged),
                "block_v": l.v,
                "block_err": l.err,
            }
        )
    return {**rec, "levels": levels, "runs": runs}


def _level(l: results.Level) -> dict:
    return {
        "level": l.level,
        "z": l.z,
        "v": l.v,
        "err": l.err,
        "count": l.count,
        "density": l.density,
        "blocks_used": l.blocks_used,
    }
