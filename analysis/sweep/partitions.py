# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The multi-partition backend of the sweep (`python3 -m analysis sweep ... --partitions P`): the
pending points as one MPI job of LAMMPS's multi-partition mode running inputs/in.partitions, each
partition taking the next point from a uloop counter. A LAMMPS ERROR ends the whole job
(docs/cluster.md, Multi-partition mode): the point with the ERROR is recorded as failed and only
the points without a marker run again, in a new job."""

import math
import os
import re
import shlex
import sys
import time
from pathlib import Path

from analysis import engines, precision, replicas, results
from analysis.paths import INPUTS, SCENE_DECK
from analysis.sweep import core, local, store
from analysis.sweep.grid import UsageError

PARTITION_DECK = INPUTS / "in.partitions"


def check(engine: engines.Engine):
    """UsageError unless the engine can run the multi-partition deck (a LAMMPS engine, the plugin
    built: the deck loads it)."""
    if not engine.is_lammps:
        raise UsageError(
            "--partitions runs LAMMPS's multi-partition mode: engine launcher or plugin"
        )
    try:
        plugin = engines.paths().get("plugin") or ""
    except FileNotFoundError as e:
        raise UsageError(str(e))
    if not Path(plugin).is_file():
        raise UsageError(f"engine {engine.name}: the plugin {plugin!r} is not built")


def deck_variable_names() -> list:
    """Every variable the scene decks define (to delete between points: clear keeps them)."""
    names = set()
    for f in sorted(INPUTS.glob("*.lmp")) + [SCENE_DECK]:
        names.update(re.findall(r"\bvariable\s+([A-Za-z_]\w*)\s+\w+", f.read_text()))
    return sorted(names - {"inputs", "plugin", "task", "ntasks", "tasks", "point_timeout"})


def prepare_job(sweep: core.Sweep, points, partitions, jobdir: Path, timeout=None, added=None):
    """Point directories, task list and the mpirun command of one multi-partition job: one task
    per replica of each point (the point's directory prepared first), or for the points in
    added ({point index: [replica]}) only those replicas, the target rule having asked for them
    (their point already prepared)."""
    tasks = jobdir / "tasks"
    (jobdir / "logs").mkdir(parents=True)
    tasks.mkdir()
    added = added or {}
    n = 0
    for p in points:
        where = f"multi-partition job {jobdir.name}"
        if p.index in added:
            pdir, ks = sweep.point_dir(p), added[p.index]
        else:
            pdir, ks = local.prepare_point(sweep, p, command=where), range(sweep.plan.initial)
        params = local.point_params(sweep, p)
        values = sweep.values(p)
        for k in ks:
            n += 1
            rdir = replicas.replica_dir(pdir, k)
            run = replicas.replica_params(params, values, pdir, k, sweep.plan)
            claimed = replicas.claim(
                pdir,
                k,
                {
                    "replica": k,
                    "seed": replicas.seed_of(values, k),
                    "params": run,
                    "command": f"{where}, task {n}",
                    "owner": jobdir.name,
                },
            )
            if not claimed:
                raise RuntimeError(f"{rdir}: replica {k} of {p.name} is claimed already")
            if k:
                lines = [f"variable {name} index {v}" for name, v in run.items()]
                lines.append(f"variable out index {rdir}")
                store.atomic_write(rdir / "point.lmp", "\n".join(lines) + "\n")
            store.atomic_write(
                tasks / f"task{n}.lmp",
                f"variable pointdir string {rdir}\ninclude {rdir}/point.lmp\n",
            )
    store.atomic_write(
        tasks / "reset.lmp", "".join(f"variable {n} delete\n" for n in deck_variable_names())
    )
    p = engines.paths()
    nparts = min(partitions, n)
    lmp = sweep.engine.command()
    if sweep.engine.family == "launcher":
        lmp += ["-var", "plugin", p["plugin"]]
    cmd = [
        p.get("mpirun") or "mpirun",
        "-np",
        str(nparts * sweep.ranks),
        *lmp,
        "-partition",
        f"{nparts}x{sweep.ranks}",
        "-in",
        str(PARTITION_DECK),
        "-nocite",
        "-log",
        str(jobdir / "logs" / "log.lammps"),
        "-plog",
        str(jobdir / "logs" / "log"),
        "-pscreen",
        str(jobdir / "logs" / "screen"),
        "-var",
        "tasks",
        str(tasks),
        "-var",
        "ntasks",
        str(n),
        "-var",
        "inputs",
        str(INPUTS),
    ]
    if timeout is not None:
        cmd += ["-var", "point_timeout", str(max(1, int(math.ceil(timeout))))]
    store.atomic_write(
        jobdir / "job.sh",
        "#!/bin/sh\n# multi-partition sweep job (python3 -m "
        "analysis sweep); uloop keeps its counter in this directory\ncd "
        + shlex.quote(str(jobdir))
        + " && rm -f tmp.lammps.variable tmp.lammps.variable.lock && \\\n  "
        + shlex.join(cmd)
        + "\n",
    )
    os.chmod(jobdir / "job.sh", 0o755)
    return cmd, nparts


def said_error(path: Path):
    """The ending an ERROR line in the last lines of a file says (engines.error_ending), or
    None."""
    return engines.error_ending("\n".join(store.tail(path, 400)))


def own_error(path: Path):
    """said_error, unless the ending is a caught signal (the abort of the job sent it)."""
    ending = said_error(path)
    return ending if ending is not None and ending.kind != "signal" else None


def print_command(
    sweep: core.Sweep, table: store.Table, pending, partitions, timeout, rerun
) -> int:
    """--print-cluster-command: prepares the job of the pending points in DIR/cluster/jobN and
    prints its command, with the sweep command (the words of rerun) that collects it after."""
    if not pending:
        print("nothing to run: every point is finished", file=sys.stderr)
        return core.report(sweep, table)
    jobdir = store.next_job_dir(sweep.out / "cluster")
    cmd, nparts = prepare_job(sweep, pending, partitions, jobdir, timeout)
    print(
        f"# {len(pending)} points on {nparts} partitions of {sweep.ranks} rank(s); "
        f"task list in {jobdir / 'tasks'}; the same in {jobdir / 'job.sh'}"
    )
    print(f"cd {shlex.quote(str(jobdir))} && rm -f tmp.lammps.variable tmp.lammps.variable.lock")
    print(shlex.join(cmd))
    print(f"# afterwards: python3 -m analysis sweep {shlex.join(rerun)} --collect")
    return 0


def run(sweep: core.Sweep, table: store.Table, pending, partitions, timeout=None, quiet=False):
    """The pending points as multi-partition jobs on this machine (local.supervised: its exit
    status)."""
    return local.supervised(
        sweep,
        table,
        lambda progress, signals: run_partitions(
            sweep, pending, table, partitions, timeout, progress, signals
        ),
        quiet,
    )


def replica_dirs(sweep: core.Sweep, p) -> list:
    """The directories of a point's replicas (claimed by a job), replica 0's first."""
    pdir = sweep.point_dir(p)
    return [replicas.replica_dir(pdir, k) for k in replicas.claims(pdir)] or [pdir]


def added_replicas(sweep: core.Sweep, p) -> list:
    """The replicas the target rule asks a point for after its job (every replica ended, no
    last word yet), or []: they run in the next job."""
    pdir, values = sweep.point_dir(p), sweep.values(p)
    found = replicas.claims(pdir)
    if not replicas.wanted_more(pdir, values, sweep.plan, found):
        return []
    summaries = {k: results.Summary.load(replicas.replica_dir(pdir, k)) for k in found}
    point = replicas.estimate(pdir, values, found, summaries)
    decision = precision.decide(
        point, [True] * point.replicas, sweep.plan.target, replicas.floor(values)
    )
    return list(range(max(found) + 1, decision.replicas))


def run_partitions(sweep, pending, table, partitions, timeout, progress, signals):
    """Runs the pending points as multi-partition jobs until each is done or failed, every
    replica a task of its own; with a target, the rule watches the replicas of the points in
    flight (stopping them through their control files) and the replicas it adds run in the
    next job. A job that ends in an ERROR is blamed on the point whose log has the ERROR line;
    when no log has it (a LAMMPS built with exceptions aborts before flushing the log) and
    several points were in flight, each of those runs again alone, in a job of its own, which
    tells which one fails."""
    suspects, added = [], {}
    while pending:
        batch, nparts = ([suspects.pop(0)], 1) if suspects else (pending, partitions)
        jobdir = store.next_job_dir(sweep.out / "partitions")
        mine = {i: ks for i, ks in added.items() if i in {p.index for p in batch}}
        cmd, nparts = prepare_job(sweep, batch, nparts, jobdir, timeout, mine)
        added = {i: ks for i, ks in added.items() if i not in mine}
        progress.message(
            f"multi-partition job {jobdir.name}: {len(batch)} points on {nparts} partitions"
        )
        watchers = {}
        if sweep.plan.target is not None:
            for p in batch:
                watchers[p.index] = replicas.PointRun(
                    sweep.engine,
                    local.point_params(sweep, p),
                    sweep.point_dir(p),
                    sweep.plan,
                    wanted=[],
                    launch=False,
                )
        proc = engines.start(cmd, jobdir, jobdir / "output.txt")
        left = {p.index: p for p in batch}

        def started(p):
            return any((d / "lammps.started").exists() for d in replica_dirs(sweep, p))

        def collect():
            for idx in list(left):
                p = left[idx]
                if idx in watchers:
                    watchers[idx].poll()
                rec = store.harvest(p, sweep.point_dir(p), sweep.values(p), sweep.plan)
                if rec is not None:
                    del left[idx]
                    table.record(p, rec)
                    if rec["status"] != "ok":
                        progress.message(f"failed: {p.name}: {rec['reason']}")
            progress.update(*table.counts(), running=sum(1 for p in left.values() if started(p)))

        try:
            while proc.poll() is None:
                signals.check()
                collect()
                time.sleep(0.1)
        finally:
            engines.stop(proc)
        collect()
        if proc.returncode != 0:
            # MPI_Abort: the point with the ERROR failed; the others in flight were killed (the
            # SIGTERM of the abort stops them with a [signal] ERROR of their own: not theirs)
            in_flight = [p for p in left.values() if started(p)]
            logs = {p.index: [d / "log.lammps" for d in replica_dirs(sweep, p)] for p in in_flight}
            blamed = [p for p in in_flight if any(own_error(f) for f in logs[p.index])]
            if not blamed and len(in_flight) == 1:
                blamed = in_flight
            elif not blamed:
                suspects = sweep.longest_first(in_flight)
                progress.message(
                    f"job {jobdir.name} ended in an error that no point's log "
                    f"shows: its {len(in_flight)} points in flight run again alone"
                )
            for p in blamed:
                del left[p.index]
                dirs = replica_dirs(sweep, p)
                rdir = next((d for d in dirs if own_error(d / "log.lammps")), dirs[0])
                # the replica's own ERROR line, else the job's (mpirun's output), else its exit
                ending = (
                    said_error(rdir / "log.lammps")
                    or said_error(rdir / "output.txt")
                    or said_error(jobdir / "output.txt")
                    or engines.classify(proc.returncode, "")
                )
                rec = store.failed_record(
                    p,
                    rdir,
                    f"LAMMPS error in multi-partition "
                    f"job {jobdir.name} (exit status {proc.returncode})",
                    proc.returncode,
                    ending=ending,
                )
                table.record(p, rec)
                progress.message(f"failed: {p.name}: {rec['error']}")
        if proc.returncode == 0 and sweep.plan.target is not None:
            for p in left.values():
                more = added_replicas(sweep, p)
                if more:
                    added[p.index] = more
        if len(left) == len(batch) and not suspects and not added:
            out = "\n".join(store.tail(jobdir / "output.txt", 20))
            raise RuntimeError(
                f"multi-partition job {jobdir} finished no point (exit status "
                f"{proc.returncode}):\n{out}"
            )
        pending = [p for p in pending if p.index in left or p.index not in {b.index for b in batch}]
        suspects = [p for p in suspects if p.index in {q.index for q in pending}]
