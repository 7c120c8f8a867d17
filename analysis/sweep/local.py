# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The local backend of the sweep: each point as its replicas (analysis/replicas.py: one engine
process each, a point's replicas side by side), points started while fewer than N processes run,
each replica with its own timeout, each point with its marker; SIGTERM and SIGINT stop the running
points. A Slurm array task runs its batch on the same runner."""

import shutil
import signal
import time
from pathlib import Path

from analysis import parameters, replicas
from analysis.progress import Progress
from analysis.sweep import store
from analysis.sweep.core import Point, Sweep


class Interrupted(Exception):
    def __init__(self, signum):
        self.signum = signum


class Signals:
    """SIGTERM / SIGINT set a flag that the scheduling loops check."""

    def __init__(self):
        self.signum = None
        self.old = {}

    def __enter__(self):
        for s in (signal.SIGTERM, signal.SIGINT):
            self.old[s] = signal.signal(s, self._handler)
        return self

    def _handler(self, signum, frame):
        self.signum = signum

    def check(self):
        if self.signum is not None:
            raise Interrupted(self.signum)

    def __exit__(self, *exc):
        for s, h in self.old.items():
            signal.signal(s, h)
        return False


def prepare_point(sweep: Sweep, point: Point, command=None, info=None, run_params=None) -> Path:
    """Wipes the point's directory and writes point.json (with the fields of info, if any, and
    the run_params of a retry) and point.lmp (before the run: replica 0's deck variables)."""
    pdir = sweep.point_dir(point)
    if pdir.exists():
        shutil.rmtree(pdir)
    pdir.mkdir(parents=True)
    lines = ["# deck variables of this point (index variables keep their first value)"]
    run = replicas.replica_params(
        point_params(sweep, point, run_params), sweep.values(point, run_params), pdir, 0, sweep.plan
    )
    lines += [f"variable {k} index {v}" for k, v in run.items()]
    lines.append(f"variable out index {pdir}")
    store.atomic_write(pdir / "point.lmp", "\n".join(lines) + "\n")
    store.atomic_json(
        pdir / "point.json",
        {
            "point": point.index,
            "dir": point.name,
            "params": point.params,
            **({"run_params": run_params} if run_params else {}),
            "engine": sweep.engine.name,
            "np": sweep.ranks,
            "command": command,
            "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
            **sweep.plan.definition(),
            **(info or {}),
        },
    )
    return pdir


def point_params(sweep: Sweep, point: Point, run_params=None) -> dict:
    """The deck variables a point's runs are given: its parameters (and those of one run of it, a
    retry at a smaller dt), asking for no restart files where the decks can be asked
    (parameters.no_restarts: nothing resumes a point, an unfinished one runs again from the
    start)."""
    return {**point.params, **(run_params or {}), **parameters.no_restarts(sweep.engine)}


def point_command(sweep: Sweep, point: Point, pdir: Path, mpi=None, run_params=None, k=0) -> list:
    """The engine command of replica k of a point (of one run of it: run_params, a retry at a
    smaller dt), its screen output off (log.lammps has it). mpi: the launcher of R > 1 ranks in
    place of the build's mpirun (srun inside a Slurm allocation), given as the words before the
    program."""
    params = point_params(sweep, point, run_params)
    return replicas.replica_command(sweep.engine, params, pdir, k, sweep.plan, sweep.ranks, mpi)


def crowd(sweep: Sweep, workers: int) -> float:
    """How much slower than alone a replica may run here: a point's replicas start together and
    share the workers' cores (up to workers - 1 other processes beside them)."""
    most = sweep.plan.target.max_replicas if sweep.plan.target else sweep.plan.replicas
    return max(1.0, (workers - 1 + most) / workers)


def run_local(
    sweep,
    pending,
    table,
    workers,
    timeouts,
    progress,
    signals,
    point_info=None,
    retry_step_limit=False,
    mpi=None,
    own=None,
    prepare=None,
    slots=None,
    owner=None,
):
    """Runs the pending points in their order, each as its replicas (replicas.PointRun: one
    engine process per replica, a point's replicas started together), a new point once fewer
    than `workers` processes run. timeouts: {point index: seconds} each replica may run
    (Sweep.timeouts); point_info: extra fields of point.json. With retry_step_limit a point that
    stops with [step_limit] runs again at once at a smaller dt (Sweep.retry_params; its timeout
    grows with its steps), and its record says so; mpi: the launcher words of R > 1 ranks
    (point_command). A Slurm array task gives own ({point index: [replica]}: the replicas it
    runs, the others run in other tasks), prepare (prepare(point, command) in place of
    prepare_point for a point's first run: the first of its tasks prepares it), slots (processes
    at once per point) and owner (its tag, in the replicas' claims); a point whose replicas still
    run elsewhere gets no record here."""
    queue = [(p, None) for p in pending]
    retries = {}  # index -> the records of its earlier runs
    running = {}  # index -> (point, run_params, PointRun)
    factor = crowd(sweep, workers) if slots is None else 1.0
    try:
        while queue or running:
            signals.check()
            while queue and sum(r[2].running() for r in running.values()) < workers:
                p, run_params = queue.pop(0)
                pdir = sweep.point_dir(p)
                cmd = point_command(sweep, p, pdir, mpi, run_params)
                if run_params is None and prepare is not None:
                    prepare(p, cmd)
                else:
                    prepare_point(sweep, p, cmd, point_info, run_params)
                limit = timeouts[p.index] * factor
                if run_params:
                    limit *= sweep.estimate(p, run_params=run_params) / sweep.estimate(p)
                run = replicas.PointRun(
                    sweep.engine,
                    point_params(sweep, p, run_params),
                    pdir,
                    sweep.plan,
                    sweep.ranks,
                    mpi,
                    slots=slots,
                    timeout=limit,
                    owner=owner,
                    wanted=None if own is None else own[p.index],
                )
                run.start()
                running[p.index] = (p, run_params, run)
            progress.update(*table.counts(), running=len(running))
            time.sleep(0.05)
            for idx in list(running):
                p, run_params, run = running[idx]
                if not run.poll():
                    continue
                signals.check()  # an engine killed by our own stop signal did not fail
                del running[idx]
                rec = point_record(p, sweep.point_dir(p), run)
                if rec is None:
                    continue
                earlier = retries.get(idx, [])
                again = None
                if retry_step_limit:
                    so_far = {**rec, "run_params": run_params or {}, "retries": earlier}
                    again = sweep.retry_params(p, so_far)
                if again is not None:
                    earlier.append(
                        {
                            "dt": sweep.dt_of(p, run_params),
                            "run_params": run_params or {},
                            "ending": rec["ending"],
                        }
                    )
                    retries[idx] = earlier
                    queue.insert(0, (p, again))
                    progress.message(f"{p.name}: {rec['error']}: runs again at dt = {again['dt']}")
                    continue
                rec = store.with_retries(rec, run_params, retries.get(idx))
                table.record(p, rec)
                if rec["status"] != "ok":
                    progress.message(f"failed: {p.name}: {rec['reason']}: {rec['error']}")
                progress.update(*table.counts(), running=len(running))
    finally:
        for _, _, run in running.values():
            run.stop()


def point_record(p: Point, pdir: Path, run: replicas.PointRun):
    """The record of a point whose run here is over: done (its measured result), failed (a
    replica did not finish: its reason, exit status and ending), or None when replicas of the
    point still run elsewhere."""
    try:
        result = run.result()
    except replicas.Failed as f:
        return store.failed_record(p, f.rdir, f.reason, f.returncode, f.wall_time, ending=f.ending)
    except ValueError as e:
        return store.failed_record(p, pdir, str(e), 0, time.time() - run.t0)
    if result is None:
        return None
    return store.done_record(p, result, result.pop("wall_time"))


def supervised(sweep: Sweep, table: store.Table, work, quiet=False):
    """Runs work(progress, signals) under a progress bar and the stop signals; the tables are
    rewritten however it ends. The exit status it calls for (128 + the signal when stopped by
    one, 1 after a RuntimeError), or None when it ran to its end."""
    progress = Progress(len(sweep.points), *table.counts(), enabled=not quiet)
    status = None
    with Signals() as signals:
        try:
            work(progress, signals)
        except Interrupted as e:
            status = 128 + e.signum
            progress.message(
                f"sweep: interrupted by signal {e.signum}; finished points are kept, "
                "rerun the same command to go on"
            )
        except RuntimeError as e:
            status = 1
            progress.message(f"sweep: error: {e}")
        finally:
            table.write()
            progress.close()
    return status


def run(
    sweep: Sweep,
    table: store.Table,
    pending,
    workers=1,
    timeout=None,
    quiet=False,
    retry_step_limit=False,
):
    """The pending points on this machine, `workers` at a time, each stopped after `timeout`
    seconds (None: the cost model's timeout of its estimate); supervised: its exit status."""
    timeouts = sweep.timeouts(pending, sweep.measured_rate(table.records), timeout)
    return supervised(
        sweep,
        table,
        lambda progress, signals: run_local(
            sweep,
            pending,
            table,
            workers,
            timeouts,
            progress,
            signals,
            retry_step_limit=retry_step_limit,
        ),
        quiet,
    )
