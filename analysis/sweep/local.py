# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The local backend of the sweep: each point as its own engine process, up to N side by side,
with its own timeout and marker; SIGTERM and SIGINT stop the running points. A Slurm array task
runs its batch on the same runner."""

import shutil
import signal
import time
from pathlib import Path

from analysis import engines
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


def prepare_point(sweep: Sweep, point: Point, command=None, info=None) -> Path:
    """Wipes the point's directory and writes point.json (with the fields of info, if any) and
    point.lmp (before the run)."""
    pdir = sweep.point_dir(point)
    if pdir.exists():
        shutil.rmtree(pdir)
    pdir.mkdir(parents=True)
    lines = ["# deck variables of this point (index variables keep their first value)"]
    lines += [f"variable {k} index {v}" for k, v in point.params.items()]
    lines.append(f"variable out index {pdir}")
    store.atomic_write(pdir / "point.lmp", "\n".join(lines) + "\n")
    store.atomic_json(
        pdir / "point.json",
        {
            "point": point.index,
            "dir": point.name,
            "params": point.params,
            "engine": sweep.engine.name,
            "np": sweep.ranks,
            "command": command,
            "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
            **(info or {}),
        },
    )
    return pdir


def point_command(sweep: Sweep, point: Point, pdir: Path, mpi=None) -> list:
    """The engine command of one point (its screen output off: log.lammps has it). mpi: the
    launcher of R > 1 ranks in place of the build's mpirun (srun inside a Slurm allocation),
    given as the words before the program."""
    return sweep.engine.scene_command(point.params, pdir, sweep.ranks, mpi=mpi, screen=False)


def run_local(
    sweep, pending, table, workers, timeout, progress, signals, commands=None, point_info=None
):
    """Runs the pending points in their order, up to `workers` at a time, each as its own engine
    process. timeout: seconds per point, None, or {point index: seconds or None}; commands:
    {point index: command} in place of point_command; point_info: extra fields of point.json."""
    queue = list(pending)
    running = {}  # index -> (point, proc, start)
    try:
        while queue or running:
            signals.check()
            while queue and len(running) < workers:
                p = queue.pop(0)
                pdir = sweep.point_dir(p)
                cmd = commands[p.index] if commands else point_command(sweep, p, pdir)
                prepare_point(sweep, p, cmd, point_info)
                running[p.index] = (p, engines.start(cmd, pdir, pdir / "output.txt"), time.time())
            progress.update(*table.counts(), running=len(running))
            time.sleep(0.05)
            for idx in list(running):
                p, proc, t0 = running[idx]
                pdir = sweep.point_dir(p)
                rc = proc.poll()
                wall = time.time() - t0
                limit = timeout.get(idx) if isinstance(timeout, dict) else timeout
                if rc is None:
                    if limit is not None and wall > limit:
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
                        table.record(p, rec)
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
                table.record(p, rec)
                if rec["status"] != "ok":
                    progress.message(f"failed: {p.name}: {rec['reason']}: {rec['error']}")
                progress.update(*table.counts(), running=len(running))
    finally:
        for p, proc, _ in running.values():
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


def run(sweep: Sweep, table: store.Table, pending, workers=1, timeout=None, quiet=False):
    """The pending points on this machine, `workers` at a time (supervised: its exit status)."""
    return supervised(
        sweep,
        table,
        lambda progress, signals: run_local(
            sweep, pending, table, workers, timeout, progress, signals
        ),
        quiet,
    )
