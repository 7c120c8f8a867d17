# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Multi-partition mode of the sweep (`python3 -m analysis sweep ... --partitions P`): the pending
points as one MPI job of LAMMPS's multi-partition mode running inputs/in.partitions, each
partition taking the next point from a uloop counter. A LAMMPS ERROR ends the whole job (see
analysis/sweep.py, Multi-partition mode): the point with the ERROR is recorded as failed and only
the points without a marker run again, in a new job."""

import math
import os
import re
import shlex
import time
from pathlib import Path

from analysis import engines
from analysis import sweep as sw

PARTITION_DECK = engines.INPUTS / "in.partitions"


def deck_variable_names() -> list:
    """Every variable the scene decks define (to delete between points: clear keeps them)."""
    names = set()
    for f in sorted(engines.INPUTS.glob("*.lmp")) + [engines.SCENE_DECK]:
        names.update(re.findall(r"\bvariable\s+([A-Za-z_]\w*)\s+\w+", f.read_text()))
    return sorted(names - {"inputs", "plugin", "task", "ntasks", "tasks", "point_timeout"})


def prepare_job(sweep: sw.Sweep, points, partitions, jobdir: Path, timeout=None):
    """Point directories, task list and the mpirun command of one multi-partition job."""
    tasks = jobdir / "tasks"
    (jobdir / "logs").mkdir(parents=True)
    tasks.mkdir()
    for i, p in enumerate(points, 1):
        pdir = sw.prepare_point(sweep, p, command=f"multi-partition job {jobdir.name}, task {i}")
        sw.atomic_write(
            tasks / f"task{i}.lmp",
            f"variable pointdir string {pdir}\ninclude {pdir}/point.lmp\n",
        )
    sw.atomic_write(
        tasks / "reset.lmp", "".join(f"variable {n} delete\n" for n in deck_variable_names())
    )
    p = engines.paths()
    nparts = min(partitions, len(points))
    engine = engines.get(sweep.engine)
    lmp = engine.command()
    if engine.family == "launcher":
        lmp += ["-var", "plugin", p["plugin"]]
    cmd = [
        p.get("mpirun") or "mpirun",
        "-np",
        str(nparts * sweep.np),
        *lmp,
        "-partition",
        f"{nparts}x{sweep.np}",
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
        str(len(points)),
        "-var",
        "inputs",
        str(engines.INPUTS),
    ]
    if timeout is not None:
        cmd += ["-var", "point_timeout", str(max(1, int(math.ceil(timeout))))]
    sw.atomic_write(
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
    return engines.error_ending("\n".join(sw.tail(path, 400)))


def run_partitions(sweep, pending, table, partitions, timeout, progress, signals):
    """Runs the pending points as multi-partition jobs until each is done or failed. A job that
    ends in an ERROR is blamed on the point whose log has the ERROR line; when no log has it (a
    LAMMPS built with exceptions aborts before flushing the log) and several points were in
    flight, each of those runs again alone, in a job of its own, which tells which one fails."""
    suspects = []
    while pending:
        batch, nparts = ([suspects.pop(0)], 1) if suspects else (pending, partitions)
        jobdir = sw.next_job_dir(sweep.out / "partitions")
        cmd, nparts = prepare_job(sweep, batch, nparts, jobdir, timeout)
        progress.message(
            f"multi-partition job {jobdir.name}: {len(batch)} points on {nparts} partitions"
        )
        proc = engines.start(cmd, jobdir, jobdir / "output.txt")
        left = {p.index: p for p in batch}

        def collect():
            for idx in list(left):
                p = left[idx]
                rec = sw.harvest(p, sweep.point_dir(p))
                if rec is not None:
                    del left[idx]
                    table.record(p, rec)
                    if rec["status"] != "ok":
                        progress.message(f"failed: {p.name}: {rec['reason']}")
            started = sum(
                1 for p in left.values() if (sweep.point_dir(p) / "lammps.started").exists()
            )
            progress.update(*table.counts(), running=started)

        try:
            while proc.poll() is None:
                signals.check()
                collect()
                time.sleep(0.1)
        finally:
            engines.stop(proc)
        collect()
        if proc.returncode != 0:
            # MPI_Abort: the point with the ERROR failed; the others in flight were killed
            in_flight = [
                p for p in left.values() if (sweep.point_dir(p) / "lammps.started").exists()
            ]
            blamed = [p for p in in_flight if said_error(sweep.point_dir(p) / "log.lammps")]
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
                pdir = sweep.point_dir(p)
                # the point's own ERROR line, else the job's (mpirun's output), else its exit
                ending = (
                    said_error(pdir / "log.lammps")
                    or said_error(pdir / "output.txt")
                    or said_error(jobdir / "output.txt")
                    or engines.classify(proc.returncode, "")
                )
                rec = sw.failed_record(
                    p,
                    pdir,
                    f"LAMMPS error in multi-partition "
                    f"job {jobdir.name} (exit status {proc.returncode})",
                    proc.returncode,
                    ending=ending,
                )
                table.record(p, rec)
                progress.message(f"failed: {p.name}: {rec['error']}")
        if len(left) == len(batch) and not suspects:
            out = "\n".join(sw.tail(jobdir / "output.txt", 20))
            raise RuntimeError(
                f"multi-partition job {jobdir} finished no point (exit status "
                f"{proc.returncode}):\n{out}"
            )
        pending = [p for p in pending if p.index in left or p.index not in {b.index for b in batch}]
        suspects = [p for p in suspects if p.index in {q.index for q in pending}]
