# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The local backend of the sweep: each point as its own engine process, up to N side by side,
with its own timeout and marker; SIGTERM and SIGINT stop the running points. A Slurm array task
runs its batch on the same runner."""

import shutil
import signal
import time
from pathlib import Path

from analysis import engines, parameters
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
    the run_params of a retry) and point.lmp (before the run)."""
    pdir = sweep.point_dir(point)
    if pdir.exists():
        shutil.rmtree(pdir)
    pdir.mkdir(parents=True)
    lines = ["# deck variables of this point (index variables keep their first value)"]
    run = {**point.params, **(run_params or {}), **parameters.no_restarts(sweep.engine)}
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
            **(info or {}),
        },
    )
    return pdir


def point_command(sweep: Sweep, point: Point, pdir: Path, mpi=None, run_params=None) -> list:
    """The engine command of one point (of one run of it: run_params, a retry at a smaller dt),
    its screen output off (log.lammps has it), asking for no restart files where the decks can
    be asked (parameters.no_restarts: nothing resumes a point, an unfinished one runs again from
    the start). mpi: the launcher of R > 1 ranks in
    place of the build's mpirun (srun inside a Slurm allocation), given as the words before the
    program."""
    params = {**point.params, **(run_params or {}), **parameters.no_restarts(sweep.engine)}
    return sweep.engine.scene_command(params, pdir, sweep.ranks, mpi=mpi, screen=False)


def run_local(
    sweep,
    pending,
    table,
    workers,
    timeouts,
    progress,
    signals,
    commands=None,
    point_info=None,
    retry_step_limit=False,
    mpi=None,
):
    """Runs the pending points in their order, up to `workers` at a time, each as its own engine
    process. timeouts: {point index: seconds} (Sweep.timeouts); commands: {point index:
    command} in place of point_command for a point's first run; point_info: extra fields of
    point.json. With retry_step_limit a point that stops with [step_limit] runs again at once at
    a smaller dt (Sweep.retry_params; its timeout grows with its steps), and its record says so;
    mpi: the launcher words of such a run (point_command)."""
    queue = [(p, None) for p in pending]
    retries = {}  # index -> the records of its earlier runs
    running = {}  # index -> (point, run_params, proc, start, limit)
    try:
        while queue or running:
            signals.check()
            while queue and len(running) < workers:
                p, run_params = queue.pop(0)
                pdir = sweep.point_dir(p)
                if run_params is None and commands:
                    cmd = commands[p.index]
                else:
                    cmd = point_command(sweep, p, pdir, mpi, run_params)
                prepare_point(sweep, p, cmd, point_info, run_params)
                limit = timeouts[p.index]
                if run_params:
                    limit *= sweep.estimate(p, run_params=run_params) / sweep.estimate(p)
                proc = engines.start(cmd, pdir, pdir / "output.txt")
                running[p.index] = (p, run_params, proc, time.time(), limit)
            progress.update(*table.counts(), running=len(running))
            time.sleep(0.05)
            for idx in list(running):
                p, run_params, proc, t0, limit = running[idx]
                pdir = sweep.point_dir(p)
                rc = proc.poll()
                wall = time.time() - t0
                if rc is None:
                    if wall > limit:
                        engines.stop(proc)
                        del running[idx]
                        rec = store.failed_record(
                            p,
                            pdir,
                            f"timeout after {limit:g} s",
                            proc.returncode,
                            wall,
                            ending=engines.classify(proc.returncode, "", timed_out=True),
                        )
                        table.record(p, store.with_retries(rec, run_params, retries.get(idx)))
                        progress.message(f"failed: {p.name}: {rec['reason']}")
                    continue
                signals.check()  # an engine killed by our own stop signal did not fail
                del running[idx]
                if rc != 0:
                    rec = store.failed_record(p, pdir, f"exit status {rc}", rc, wall)
                else:
                    try:
                        rec = store.done_record(p, store.read_result(pdir), wall)
                    except ValueError as e:
                        rec = store.failed_record(p, pdir, str(e), rc, wall)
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
        for _, _, proc, _, _ in running.values():
            engines.stop(proc)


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
