# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis sweep: a grid of scene runs over any deck variables, resumable, on N workers.

Synopsis

    python3 -m analysis sweep --grid NAME=SPEC [NAME=SPEC ...] [--set NAME=VALUE ...]
        [--engine launcher|plugin[:YEAR]|reference] [--np R] [--workers N] [--timeout SECONDS]
        [--retry-failed] [--quiet] --out DIR
        [--partitions P [--print-cluster-command]] [--collect]
        [--slurm [--submit] | --status | --resubmit] [--task-work SECONDS] [--max-running M]
        [--time-limit TIME] [--partition P] [--account A] [--qos Q] [--sbatch OPTION ...]
        [--setup LINE ...] [--srun COMMAND]

    python3 -m analysis sweep --grid f=0.3:0.7:0.1 s=5,10,20,40 \\
        --set h=4 cycles=200 equilibrate=20 blocks=10 --workers 2 --out runs/fs-h4

Grid and fixed values. NAME is any variable of inputs/parameters.lmp (its `variable NAME index`
lines); SPEC is START:STOP:STEP (inclusive: STOP is included when it lies within 1e-9 steps of the
grid) or a comma list (5,10,20,40; yes,no). The points are the Cartesian product of the grid
variables, the first one varying slowest. --set gives values common to every point; variables set
nowhere keep the deck defaults. Values are checked against the deck's own check_variable lines
(integer, real interval, choice) and written canonically (integers as integers, reals with 12
significant digits), so that `0.30` and `0.3` are the same point. `out`, `resume` and
`restart_file` belong to the tool (every point has its own directory). Any bad input (unknown
variable, empty or malformed range, non-numeric or out-of-range value, unknown engine, an engine
that is not built: "reference kernel not built") stops with a message and exit status 2 before
anything is started or created.

Engines. `launcher` (build/bin/lmp_sawtooth) and `plugin` (the PLUGIN host loading
sawtoothplugin.so) run inputs/in.sawtooth with -var NAME VALUE; `reference` runs the reference
kernel (engines.paths()["reference"]) as `sawtooth-ref --NAME VALUE ... --out DIR`. --np R runs
each point on R MPI ranks (LAMMPS engines). --workers N points run side by side.

Layout of DIR.

    sweep.json             the sweep definition (engine, np, grid, fixed values)
    points/p0007_f0.5_s10/ one directory per point: point.json (written before the run), the
                           engine's outputs (summary.json, strata.dat, restart.*, log.lammps),
                           output.txt (the engine's stdout and stderr), and exactly one marker
                           when the point is over: done.json or failed.json
    results.csv            one row per point: point, dir, the parameters, flow, err, blocks_done,
                           levels_used, wall_time, status (ok | failed | pending), error
                           (wall_time: seconds of the engine process; in multi-partition mode,
                           of the point's part of the job)
    profiles.csv           one row per point and level with grains: point, the parameters, level,
                           z, v, err, count, density, blocks_used

Resume. A point is finished only when its marker exists. done.json is written after the engine
exited with status 0 and its summary.json was read and found complete (all blocks done, a finite
flow); it carries the whole result (flow, levels), so the tables are rebuilt from markers alone.
Markers and tables are written atomically (temporary file, fsync, rename, fsync of the directory):
a sweep killed at any moment, SIGKILL included, loses no finished point and never records a
half-written one. Rerunning the same command skips points with markers, wipes the directory of
every unfinished point and runs it again from the start (not from its latest restart.STEP: a
continued run reneighbours at other steps, so it would agree with an uninterrupted one only to
round-off growth, and the tables of a resumed sweep are meant to be identical). Engines run in
their own process group and die with the sweep (Linux parent-death signal); SIGTERM and SIGINT
stop the running points, rewrite the tables and exit with 143 / 130. Rerunning into an existing
DIR with a different definition (grid, fixed values, engine, np) is refused with the differences
listed: use a new DIR for a new sweep (--workers, --timeout, --partitions may change between
runs). Two sweeps cannot run into one DIR at the same time (a lock file).

Failures. A point whose engine exits with a non-zero status (a LAMMPS ERROR such as an
overlap_limit stop, a lost grain, an invalid value), runs longer than --timeout, or leaves an
incomplete or unreadable summary is recorded in failed.json (reason, exit status, the tail of its
log and output, and ending: {kind, message}, how the engine ended as engines.classify reads it
from the engine's `ERROR: [tag]` line: overlap_limit, step_limit, non_finite, lost_grains, error,
killed or timeout) and in results.csv (status failed, error = the engine's ERROR line); the other
points go on. Failed points are not retried on a rerun unless --retry-failed is given. The final report
lists the failures; the exit status is 1 if any point failed (or is left unfinished), else 0.

Order. Points run longest first, in every mode (local, multi-partition, Slurm), by the estimate
of analysis/cost.py: grains (h x width) times steps (cycles x round(1/(f dt))) at the engine's
grain-steps per second (measured on this sweep's finished points once any took over 5 s): the
points of a grid differ in cost more than 16 times, and a long point started last leaves the
other cores idle at the end.

Progress. A bar on stderr shows points finished, failures, running points, elapsed time and the
estimated time remaining (from the points finished so far in this run); without a terminal one
line is printed per finished point. --quiet turns it off.

Multi-partition mode (one MPI job; analysis/partitions.py). --partitions P runs the pending
points as one job of LAMMPS's multi-partition mode,

    mpirun -np P*R lmp_sawtooth -partition PxR -in inputs/in.partitions -var tasks ... -var ntasks N

Each partition takes the next point from a `uloop` counter (the next value goes to whichever
partition asks first, i.e. whichever is free), reads DIR/points/.../point.lmp (the point's
values as index variables, which win over the defaults of parameters.lmp), runs the deck
inputs/in.sawtooth into the point's own directory, deletes the deck variables, `clear`s and
loops. A point whose run finished all its blocks gets lammps.done (the tool turns it into
done.json after reading its summary); --timeout becomes LAMMPS's `timer timeout` per point.
Each job lives in DIR/partitions/jobN/ (see below for what happens on an ERROR). Per-point logs are
DIR/points/.../log.lammps, partition logs DIR/partitions/jobN/logs/. Serial points (R = 1) give
the normal path's summary.json, apart from the run id and the timing (the tests check it).

    --partitions P --print-cluster-command  prepares the job (sweep.json, point directories, the
        task list in DIR/cluster/jobN/tasks) and prints the command (also in job.sh) without
        running anything: submit it on a cluster, then gather the table with the same sweep
        command and --collect (or just rerun it: finished points are collected, the rest run).
    --collect  only gathers: turns finished partition runs into markers, writes the tables and
        the report, starts nothing.
A LAMMPS ERROR cannot be survived by the other partitions: Error::all, with more than one
partition, aborts the universe (MPI_Abort, or in an exceptions build an abort exception that the
lmp executable turns into MPI_Abort), and Error::one MPI_Aborts its partition, which Open MPI
turns into the end of the whole job. What the tool does instead: the point with the ERROR gets
failed.json, points finished before the abort keep their markers, and only the points without a
marker run again, in a new job. When no point's log shows the ERROR (an exceptions build aborts
before flushing it), each point that was in flight runs again alone, in a job of its own.
Do not run a local sweep into DIR while a cluster job is still writing into it: the local run
would wipe that job's unfinished points (a local run refuses to start while a Slurm job of the
sweep is queued or running).

Slurm array jobs (analysis/slurm.py; job script analysis/slurm_array.sh.in).

    --slurm  writes DIR/slurm/jobN/job.sh, one array job for the points that are neither done nor
        queued: the points are packed into batches of about --task-work seconds of estimated work
        (default 1800: sites discourage array tasks of seconds), longest first into the lightest
        batch; array task K runs batch K, point after point, each exactly as the local path runs
        it (same engine command; --np R ranks through srun), in its own directory, with its own
        timeout (--timeout, else 3 x its estimate + 60 s) and its own done.json or failed.json, so
        a failing point does not stop its batch-mates. The task's --time is the sum of its
        points' timeouts + 300 s (or --time-limit); --max-running M gives --array=0-N%M;
        --partition, --account, --qos and --sbatch OPTION become #SBATCH lines, --setup LINE
        shell lines before the run (module load ...); the SAWTOOTH_* variables of the
        environment (build directory, install prefix) are exported in the script. Logs:
        DIR/slurm/jobN/logs/task-K.out. batches.json lists every task's points and commands.
    --submit  with --slurm: submits it (sbatch --parsable; the id goes to jobN/job_id).
    --status  per point done / failed / running / pending / missing, from the markers and the
        scheduler (squeue; then sacct where accounting is enabled, else scontrol); exit status 0
        when every point is done, 1 when some failed or are missing, 3 while the rest is queued.
        Also rewrites the tables.
    --collect  the tables from the markers, exactly as for a local run.
    --resubmit  a new array job for the failed and the missing points only (missing: never
        submitted, or their task was cancelled, timed out or lost with its node); points still
        queued or running in a live task are left to it.
A cancelled task (scancel, the time limit) stops its running point, which gets no marker (it is
missing, not failed) and leaves its finished points alone; a lock per point (DIR/slurm/locks)
keeps two tasks from running one point at once, and a task skips points that already have a
marker, so a requeued or resubmitted task duplicates nothing. (uloop's counter lives in tmp.lammps.variable in the
job's directory: the job must start without a stale one, which job.sh removes.)
"""

import argparse
import csv
import fcntl
import io
import itertools
import json
import math
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from analysis import cost, engines, parameters, results
from analysis.progress import Progress

RESERVED = {
    "out": "every point gets its own directory under --out",
    "resume": "points are restarted by the sweep itself",
    "restart_file": "points are restarted by the sweep itself",
}
RESULT_FIELDS = ["flow", "err", "blocks_done", "levels_used", "wall_time", "status", "error"]
PROFILE_FIELDS = ["level", "z", "v", "err", "count", "density", "blocks_used"]
LOG_TAIL = 40
EXIT_BAD_INPUT = 2


class UsageError(Exception):
    """Bad command-line input: reported, exit status 2, nothing started."""


# ---------------------------------------------------------------------------------------------
# Deck variables and values


def _number(text):
    try:
        x = float(text)
    except ValueError:
        return None
    return x if math.isfinite(x) else None


def canonical(spec: parameters.Spec, raw: str) -> str:
    """The value as it is passed to the engine; UsageError if the deck would reject it."""
    raw = raw.strip()
    if not raw or any(c.isspace() for c in raw) or any(c in raw for c in "\"'$&#{}"):
        raise UsageError(f"{spec.name} = {raw!r}: not a valid value")
    if spec.kind is None:
        return raw
    if spec.kind == "choice":
        if raw not in spec.choices:
            raise UsageError(f"{spec.name} = {raw}: must be {spec.describe()}")
        return raw
    x = _number(raw)
    if x is None:
        if raw == spec.text:  # e.g. nlevels auto
            return raw
        raise UsageError(
            f"{spec.name} = {raw}: not a number; {spec.name} must be {spec.describe()}"
        )
    if spec.kind == "int":
        if not x.is_integer():
            raise UsageError(f"{spec.name} = {raw}: must be {spec.describe()}")
        value = str(int(x))
    else:
        value = f"{x:.12g}"
    below = x < spec.low or (spec.low_open and x == spec.low)
    above = x > spec.high or (spec.high_open and x == spec.high)
    if below or above:
        raise UsageError(f"{spec.name} = {raw}: must be {spec.describe()}")
    return value


def parse_values(spec: parameters.Spec, text: str) -> list:
    """START:STOP:STEP (inclusive) or a comma list -> canonical values (UsageError if bad)."""
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise UsageError(f"{spec.name}={text}: a range is START:STOP:STEP")
        nums = [_number(p) for p in parts]
        if any(n is None for n in nums):
            bad = [p for p, n in zip(parts, nums) if n is None]
            raise UsageError(f"{spec.name}={text}: not a number: {', '.join(map(repr, bad))}")
        start, stop, step = nums
        if step == 0:
            raise UsageError(f"{spec.name}={text}: the step must not be zero")
        n = math.floor((stop - start) / step + 1e-9)
        if n < 0:
            raise UsageError(
                f"{spec.name}={text}: empty range (from {parts[0]} to {parts[1]} "
                f"in steps of {parts[2]} gives no value)"
            )
        if n > 100000:
            raise UsageError(f"{spec.name}={text}: {n + 1} values: too many")
        values = [canonical(spec, repr(start + k * step)) for k in range(n + 1)]
    else:
        items = text.split(",")
        if any(not it.strip() for it in items):
            raise UsageError(f"{spec.name}={text}: empty value in the list")
        values = [canonical(spec, it) for it in items]
    seen = []
    for v in values:
        if v in seen:
            raise UsageError(f"{spec.name}={text}: the value {v} appears twice")
        seen.append(v)
    return values


def _assignments(items, what, specs):
    out = []
    for item in items:
        if "=" not in item:
            raise UsageError(f"{what} {item!r}: expected NAME=VALUE")
        name, text = item.split("=", 1)
        name = name.strip()
        if name in RESERVED:
            raise UsageError(f"{what} {name}: not a sweep variable ({RESERVED[name]})")
        if name not in specs:
            raise UsageError(
                f"{what} {name}: unknown deck variable (the variables of "
                f"inputs/parameters.lmp: {', '.join(sorted(specs))})"
            )
        if not text.strip():
            raise UsageError(f"{what} {name}: no value given")
        out.append((name, text.strip()))
    return out


# ---------------------------------------------------------------------------------------------
# The sweep and its points


@dataclass
class Point:
    index: int
    params: dict  # grid values then fixed values, canonical strings
    name: str  # directory name under points/


@dataclass
class Sweep:
    out: Path
    engine: str
    np: int
    grid: list  # [(name, [values])]
    fixed: list  # [(name, value)]
    points: list = field(default_factory=list)

    def definition(self) -> dict:
        return {
            "engine": self.engine,
            "np": self.np,
            "grid": [[n, list(v)] for n, v in self.grid],
            "set": [[n, v] for n, v in self.fixed],
        }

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
        return self.out / "points" / p.name

    def values(self, p: Point) -> dict:
        """Every deck variable of the point: its parameters over the deck's defaults."""
        return {**parameters.defaults(), **p.params}

    def estimate(self, p: Point, rate=None) -> float:
        """Estimated wall time of the point in seconds (analysis/cost.py)."""
        return cost.seconds(self.values(p), self.engine, self.np, rate)

    def longest_first(self, points, rate=None) -> list:
        """The points by estimated cost, longest first (grid order among equal costs): the
        longest ones no longer start last, when the others are done and cores sit idle."""
        return sorted(points, key=lambda p: -self.estimate(p, rate))

    def measured_rate(self, records) -> float:
        """Grain-steps per second per rank measured on this sweep's finished points, or None."""
        pts = {p.index: p for p in self.points}
        return cost.measured_rate(
            [
                (self.values(pts[i]), self.np, r.get("wall_time"))
                for i, r in records.items()
                if r["status"] == "ok" and i in pts
            ]
        )


def build_sweep(args) -> Sweep:
    """Validates the command line into a Sweep (UsageError on any problem; creates nothing)."""
    if args.np < 1:
        raise UsageError("--np must be at least 1")
    if args.workers < 1:
        raise UsageError("--workers must be at least 1")
    if args.timeout is not None and not args.timeout > 0:
        raise UsageError("--timeout must be positive (seconds)")
    modes = [
        m
        for m, on in (
            ("--slurm", args.slurm or args.submit),
            ("--status", args.status),
            ("--resubmit", args.resubmit),
            ("--partitions", args.partitions),
            ("--collect", args.collect),
        )
        if on
    ]
    if len(modes) > 1:
        raise UsageError(f"{' and '.join(modes)} exclude each other")
    if args.partitions is not None and args.partitions < 1:
        raise UsageError("--partitions must be at least 1")
    if args.print_cluster_command and args.partitions is None:
        raise UsageError("--print-cluster-command needs --partitions P")
    if args.partitions is not None and args.engine == "reference":
        raise UsageError(
            "--partitions runs LAMMPS's multi-partition mode: engine launcher or plugin"
        )
    if args.slurm or args.submit or args.status or args.resubmit:
        from analysis import slurm

        slurm.options_from(args)
    if args.engine == "reference" and args.np != 1:
        raise UsageError("--np applies to the LAMMPS engines only")
    out_text = str(args.out)
    if any(c.isspace() for c in out_text) or any(c in out_text for c in "\"'$&#{}"):
        raise UsageError(
            f"--out {out_text!r}: LAMMPS cannot take a path with spaces, quotes, "
            "'$', '&', '#' or braces"
        )
    specs = parameters.SPECS
    grid_items = _assignments([x for group in args.grid for x in group], "--grid", specs)
    set_items = _assignments([x for group in args.set for x in group], "--set", specs)
    names = [n for n, _ in grid_items] + [n for n, _ in set_items]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise UsageError(f"variable given more than once (in --grid / --set): {', '.join(dup)}")
    grid = [(n, parse_values(specs[n], t)) for n, t in grid_items]
    fixed = []
    for n, t in set_items:
        if "," in t or ":" in t:
            raise UsageError(f"--set {n}={t}: one value only (ranges and lists go in --grid)")
        fixed.append((n, canonical(specs[n], t)))
    check_engine(args.engine, args.partitions is not None, names)
    sweep = Sweep(Path(args.out).resolve(), args.engine, args.np, grid, fixed)
    sweep.make_points()
    for point in sweep.points:
        check_protocol(point.params, specs)
    return sweep


def check_protocol(params, specs):
    """UsageError unless equilibrate < cycles and blocks divides cycles - equilibrate (the
    engines would refuse every such point)."""
    value = {k: int(params.get(k, specs[k].text)) for k in ("cycles", "equilibrate", "blocks")}
    cycles, equilibrate, blocks = value["cycles"], value["equilibrate"], value["blocks"]
    if equilibrate >= cycles:
        raise UsageError(f"equilibrate = {equilibrate} must be smaller than cycles = {cycles}")
    if (cycles - equilibrate) % blocks:
        raise UsageError(
            f"blocks = {blocks} does not divide cycles - equilibrate = {cycles} - "
            f"{equilibrate} = {cycles - equilibrate}: choose blocks among its "
            "divisors"
        )


def check_engine(engine, partitions=False, names=()):
    """UsageError unless the engine is built here (and the kernel has an option for each name)."""
    try:
        eng = engines.get(engine)
        why = eng.missing()
    except FileNotFoundError as e:
        raise UsageError(str(e))
    if engine == "reference":
        if why:
            raise UsageError(f"{why}: build sawtooth-ref or choose another --engine")
        try:
            options = eng.options()
        except (OSError, subprocess.SubprocessError) as e:
            raise UsageError(f"reference kernel {engines.paths()['reference']} does not run: {e}")
        missing = [n for n in names if n not in options and n.replace("_", "-") not in options]
        if options and missing:
            raise UsageError(
                f"the reference kernel has no option for {', '.join(missing)} "
                f"(sawtooth-ref --help lists its options)"
            )
        return
    if why:
        raise UsageError(why)
    plugin = engines.paths().get("plugin") or ""
    if partitions and not Path(plugin).is_file():
        raise UsageError(f"engine {engine}: the plugin {plugin!r} is not built")


def check_existing(sweep: Sweep):
    """Refuses an --out that holds something else than this sweep (UsageError)."""
    out = sweep.out
    if not out.exists():
        return
    if not out.is_dir():
        raise UsageError(f"--out {out}: exists and is not a directory")
    sj = out / "sweep.json"
    if not sj.exists():
        if any(not f.name.startswith(".") for f in out.iterdir()):
            raise UsageError(
                f"--out {out}: exists, is not empty and holds no sweep "
                "(no sweep.json): choose a new directory"
            )
        return
    try:
        old = json.loads(sj.read_text())["definition"]
    except (ValueError, KeyError) as e:
        raise UsageError(f"{sj}: unreadable ({e}); choose a new --out")
    new = sweep.definition()
    if old != new:
        diffs = [
            f"  {k}: recorded {json.dumps(old.get(k))}, now {json.dumps(new.get(k))}"
            for k in new
            if old.get(k) != new.get(k)
        ]
        raise UsageError(
            f"--out {out} holds a different sweep (sweep.json):\n"
            + "\n".join(diffs)
            + "\nrerun with the recorded definition to resume it, or choose a new "
            "--out"
        )


# ---------------------------------------------------------------------------------------------
# Files: atomic writes, markers, tables


def atomic_write(path, text: str):
    """Writes text to path so that path is either the old or the whole new file, even on SIGKILL
    or power loss: a temporary file in the same directory, fsync, rename, fsync of the directory."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp.{os.getpid()}")
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def atomic_json(path, data):
    atomic_write(path, json.dumps(data, indent=1) + "\n")


def read_json(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None


def tail(path, n=LOG_TAIL):
    try:
        with open(path, "rb") as f:
            f.seek(0, 2)
            size = f.tell()
            f.seek(max(0, size - 200 * n))
            data = f.read().decode("utf-8", "replace")
    except OSError:
        return []
    return data.splitlines()[-n:]


def point_ending(pdir: Path, returncode) -> engines.Ending:
    """How a point's engine process ended: engines.classify of its output.txt (and of its
    log.lammps when the screen output, often off, has no ERROR line)."""
    output = "\n".join(tail(pdir / "output.txt", 400))
    return engines.Run(returncode, output, "", pdir).ending


def read_result(pdir: Path):
    """The summary of a finished run as a result dict; ValueError(reason) if it is not complete."""
    try:
        s = results.Summary.load(pdir)
    except ValueError:
        raise ValueError("no readable summary.json")
    why = s.incomplete_reason()
    if why:
        raise ValueError(why)
    try:
        flow, err = s.flow
        levels = [{k: getattr(l, k) for k in PROFILE_FIELDS} for l in s.levels()]
        levels_used = s.data.get("levels_used", len(levels))
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError(f"summary.json lacks {e}")
    return {
        "flow": flow,
        "err": err,
        "blocks_done": s.blocks_done,
        "levels_used": levels_used,
        "levels": levels,
    }


def done_record(point: Point, result: dict, wall_time: float) -> dict:
    return {
        "status": "ok",
        "point": point.index,
        "dir": point.name,
        "params": point.params,
        "wall_time": wall_time,
        **result,
    }


def failed_record(
    point: Point, pdir: Path, reason: str, returncode=None, wall_time=None, ending=None
) -> dict:
    """The record of a failed point. reason: what the sweep saw (exit status, timeout, an
    incomplete summary); ending: how the engine ended (default: point_ending), recorded as
    `ending` {kind, message}, and its message as `error` (none for a timeout: the sweep stopped
    the run). A process that finished but left no complete result ended in an error."""
    ending = ending or point_ending(pdir, returncode)
    error = "" if ending.ok or ending.kind == "timeout" else ending.message
    if ending.ok:
        ending = engines.Ending("error", reason)
    return {
        "status": "failed",
        "point": point.index,
        "dir": point.name,
        "params": point.params,
        "reason": reason,
        "returncode": returncode,
        "wall_time": wall_time,
        "error": error,
        "ending": {"kind": ending.kind, "message": ending.message},
        "log_tail": tail(pdir / "log.lammps"),
        "output_tail": tail(pdir / "output.txt", 15),
    }


def load_marker(point: Point, pdir: Path):
    """The record of a finished point (done.json or failed.json matching its parameters)."""
    for name in ("done.json", "failed.json"):
        rec = read_json(pdir / name)
        if rec and rec.get("params") == point.params and rec.get("status") in ("ok", "failed"):
            return rec
    return None


def _fmt(x):
    if x is None:
        return ""
    if isinstance(x, float):
        return repr(x)
    return str(x)


class Table:
    """The records of all points; results.csv and profiles.csv rewritten atomically from them."""

    def __init__(self, sweep: Sweep, tables=True, stamp=None):
        """tables=False: markers only (a Slurm array task: other tasks write markers at the same
        time, the tables are rebuilt from all markers by --collect / --status); stamp: fields
        added to every record written (which Slurm task ran the point)."""
        self.sweep = sweep
        self.records = {}
        self.tables = tables
        self.stamp = stamp or {}

    def counts(self):
        ok = sum(1 for r in self.records.values() if r["status"] == "ok")
        return ok, len(self.records) - ok

    def record(self, point: Point, rec: dict, write_marker=True):
        pdir = self.sweep.point_dir(point)
        rec = {**rec, **self.stamp}
        if write_marker:
            atomic_json(pdir / ("done.json" if rec["status"] == "ok" else "failed.json"), rec)
        self.records[point.index] = rec
        self.write()

    def write(self):
        if not self.tables:
            return
        names = self.sweep.param_names
        res, prof = io.StringIO(), io.StringIO()
        rw, pw = csv.writer(res, lineterminator="\n"), csv.writer(prof, lineterminator="\n")
        rw.writerow(["point", "dir"] + names + RESULT_FIELDS)
        pw.writerow(["point"] + names + PROFILE_FIELDS)
        for p in self.sweep.points:
            rec = self.records.get(p.index)
            values = [p.params[n] for n in names]
            if rec is None:
                rw.writerow([p.index, p.name] + values + [""] * 5 + ["pending", ""])
                continue
            if rec["status"] == "ok":
                rw.writerow(
                    [p.index, p.name]
                    + values
                    + [
                        _fmt(rec[k])
                        for k in ("flow", "err", "blocks_done", "levels_used", "wall_time")
                    ]
                    + ["ok", ""]
                )
                for lev in rec["levels"]:
                    pw.writerow([p.index] + values + [_fmt(lev[k]) for k in PROFILE_FIELDS])
            else:
                error = rec.get("reason", "")
                if rec.get("error"):
                    error += ": " + rec["error"]
                rw.writerow(
                    [p.index, p.name]
                    + values
                    + ["", "", "", "", _fmt(rec.get("wall_time")), "failed", error]
                )
        atomic_write(self.sweep.out / "results.csv", res.getvalue())
        atomic_write(self.sweep.out / "profiles.csv", prof.getvalue())


def harvest(point: Point, pdir: Path):
    """A record for a point finished by a multi-partition job (lammps.done / lammps.incomplete
    written by inputs/in.partitions), or None."""
    meta = read_json(pdir / "point.json")
    if not meta or meta.get("params") != point.params:
        return None
    started = pdir / "lammps.started"
    t0 = started.stat().st_mtime if started.exists() else None
    for marker in ("lammps.done", "lammps.incomplete"):
        m = pdir / marker
        if m.exists():
            wall = m.stat().st_mtime - t0 if t0 is not None else None
            if marker == "lammps.incomplete":
                reason = "timeout: the run stopped before all blocks (timer timeout)"
                return failed_record(
                    point, pdir, reason, wall_time=wall, ending=engines.Ending("timeout", reason)
                )
            try:
                return done_record(point, read_result(pdir), wall)
            except ValueError as e:  # the deck finished the point, its summary is incomplete
                return failed_record(
                    point, pdir, str(e), wall_time=wall, ending=engines.Ending("finished")
                )
    return None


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
    atomic_write(pdir / "point.lmp", "\n".join(lines) + "\n")
    atomic_json(
        pdir / "point.json",
        {
            "point": point.index,
            "dir": point.name,
            "params": point.params,
            "engine": sweep.engine,
            "np": sweep.np,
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
    return engines.get(sweep.engine).scene_command(
        point.params, pdir, sweep.np, mpi=mpi, screen=False
    )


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
                        rec = failed_record(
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
                    rec = failed_record(p, pdir, f"exit status {rc}", rc, wall)
                else:
                    try:
                        rec = done_record(p, read_result(pdir), wall)
                    except ValueError as e:
                        rec = failed_record(p, pdir, str(e), rc, wall)
                table.record(p, rec)
                if rec["status"] != "ok":
                    progress.message(f"failed: {p.name}: {rec['reason']}: {rec['error']}")
                progress.update(*table.counts(), running=len(running))
    finally:
        for p, proc, _ in running.values():
            engines.stop(proc)


# ---------------------------------------------------------------------------------------------
# Jobs (multi-partition: analysis/partitions.py; Slurm: analysis/slurm.py)


def next_job_dir(base: Path) -> Path:
    """base/jobN for the first N not taken (each job keeps its files, later jobs add to them)."""
    base.mkdir(parents=True, exist_ok=True)
    n = 1
    while (base / f"job{n}").exists():
        n += 1
    return base / f"job{n}"


# ---------------------------------------------------------------------------------------------
# Command


def add_parser(sub):
    d = sub.add_parser(
        "sweep",
        help="run a resumable grid of scenes over deck variables",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    d.add_argument(
        "--grid",
        nargs="+",
        action="append",
        default=[],
        metavar="NAME=SPEC",
        help="grid variables: NAME=START:STOP:STEP (inclusive) or NAME=a,b,c",
    )
    d.add_argument(
        "--set",
        nargs="+",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="values common to all points",
    )
    d.add_argument(
        "--engine",
        type=engines.argument,
        default="launcher",
        help="launcher | plugin | plugin:YEAR | reference",
    )
    d.add_argument("--np", type=int, default=1, help="MPI ranks per point (LAMMPS engines)")
    d.add_argument("--workers", type=int, default=1, help="points run side by side")
    d.add_argument("--timeout", type=float, default=None, help="seconds allowed per point")
    d.add_argument("--out", required=True, help="sweep directory (runs/NAME)")
    d.add_argument("--retry-failed", action="store_true", help="run failed points again")
    d.add_argument(
        "--partitions",
        type=int,
        default=None,
        metavar="P",
        help="run as one LAMMPS multi-partition job with P partitions",
    )
    d.add_argument(
        "--print-cluster-command",
        action="store_true",
        help="with --partitions: prepare the job, print its command, run nothing",
    )
    d.add_argument(
        "--collect", action="store_true", help="gather finished points into the tables; run nothing"
    )
    d.add_argument("--quiet", action="store_true", help="no progress bar")
    c = d.add_argument_group("Slurm (see 'Slurm array jobs' above)")
    c.add_argument(
        "--slurm",
        action="store_true",
        help="write a Slurm array job for the points not yet run (DIR/slurm/jobN)",
    )
    c.add_argument("--submit", action="store_true", help="with --slurm: sbatch it as well")
    c.add_argument(
        "--status",
        action="store_true",
        help="done/failed/running/pending/missing points and the jobs' tasks",
    )
    c.add_argument(
        "--resubmit",
        action="store_true",
        help="submit a new array job for the failed and missing points only",
    )
    c.add_argument(
        "--task-work",
        type=float,
        default=1800.0,
        metavar="SECONDS",
        help="estimated work per array task: points are batched to about this (default 1800)",
    )
    c.add_argument(
        "--max-running",
        type=int,
        default=None,
        metavar="M",
        help="at most M array tasks at once (--array=0-N%%M)",
    )
    c.add_argument(
        "--time-limit",
        default=None,
        metavar="TIME",
        help="per-task time limit (default: from the estimated cost)",
    )
    c.add_argument("--partition", default=None, help="sbatch --partition")
    c.add_argument("--account", default=None, help="sbatch --account")
    c.add_argument("--qos", default=None, help="sbatch --qos")
    c.add_argument(
        "--sbatch",
        action="append",
        default=[],
        metavar="OPTION",
        help="a further sbatch option for the job script, e.g. --sbatch=--mem=2G (repeatable)",
    )
    c.add_argument(
        "--setup",
        action="append",
        default=[],
        metavar="LINE",
        help="a shell line the job runs first, e.g. --setup 'module load openmpi' (repeatable)",
    )
    c.add_argument(
        "--srun",
        default="srun",
        metavar="COMMAND",
        help="launcher of --np R > 1 ranks inside a task (default srun; e.g. 'srun --mpi=pmix')",
    )
    d.set_defaults(run=run)


def report(sweep: Sweep, table: Table, stream=sys.stdout) -> int:
    ok, failed = table.counts()
    pending = len(sweep.points) - ok - failed
    print(
        f"sweep {sweep.out}: {len(sweep.points)} points: {ok} ok, {failed} failed, "
        f"{pending} pending   ({sweep.out / 'results.csv'}, {sweep.out / 'profiles.csv'})",
        file=stream,
    )
    fails = [r for i, r in sorted(table.records.items()) if r["status"] != "ok"]
    if fails:
        print("failed points:", file=stream)
        for r in fails:
            print(
                f"  {r['dir']}: {r['reason']}" + (f": {r['error']}" if r.get("error") else ""),
                file=stream,
            )
            print(f"    log: {sweep.out / 'points' / r['dir'] / 'failed.json'}", file=stream)
    return 1 if failed or pending else 0


def run(args):
    from analysis import partitions

    try:
        sweep = build_sweep(args)
        check_existing(sweep)
    except UsageError as e:
        print(f"sweep: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT

    out = sweep.out
    out.mkdir(parents=True, exist_ok=True)
    lock = open(out / ".lock", "w")  # not inherited by the engines (close-on-exec)
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        print(f"sweep: error: another sweep is running into {out}", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        check_existing(sweep)  # again, under the lock
    except UsageError as e:
        print(f"sweep: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if not (out / "sweep.json").exists():
        atomic_json(
            out / "sweep.json",
            {
                "definition": sweep.definition(),
                "deck": str(engines.SCENE_DECK.relative_to(engines.REPO)),
                "points": len(sweep.points),
                "created": time.strftime("%Y-%m-%dT%H:%M:%S"),
                "provenance": engines.get(sweep.engine).provenance(),
            },
        )
    (out / "points").mkdir(exist_ok=True)

    table = Table(sweep)
    pending = []
    for p in sweep.points:
        pdir = sweep.point_dir(p)
        rec = load_marker(p, pdir) if pdir.exists() else None
        if rec is None and pdir.exists():
            rec = harvest(p, pdir)  # finished by a multi-partition (cluster) job
            if rec is not None:
                table.record(p, rec)
                continue
        if rec is not None and rec["status"] == "failed" and args.retry_failed:
            rec = None
        if rec is None:
            pending.append(p)
        else:
            table.records[p.index] = rec
    table.write()

    if args.collect:
        return report(sweep, table)
    if args.slurm or args.submit or args.status or args.resubmit:
        from analysis import slurm

        return slurm.command(args, sweep, table)
    try:
        from analysis import slurm

        live = slurm.live_jobs(out)
    except slurm.SlurmError:
        live = []
    if live:
        print(
            f"sweep: error: Slurm job(s) {', '.join(live)} of this sweep are still queued or "
            "running: wait for them (--status) or scancel them before running it here",
            file=sys.stderr,
        )
        return EXIT_BAD_INPUT
    pending = sweep.longest_first(pending, sweep.measured_rate(table.records))
    if args.print_cluster_command:
        if not pending:
            print("nothing to run: every point is finished", file=sys.stderr)
            return report(sweep, table)
        jobdir = next_job_dir(out / "cluster")
        cmd, nparts = partitions.prepare_job(sweep, pending, args.partitions, jobdir, args.timeout)
        print(
            f"# {len(pending)} points on {nparts} partitions of {sweep.np} rank(s); "
            f"task list in {jobdir / 'tasks'}; the same in {jobdir / 'job.sh'}"
        )
        print(
            f"cd {shlex.quote(str(jobdir))} && "
            "rm -f tmp.lammps.variable tmp.lammps.variable.lock"
        )
        print(shlex.join(cmd))
        print(
            f"# afterwards: python3 -m analysis sweep {' '.join(map(shlex.quote, _argv_hint()))} "
            "--collect"
        )
        return 0

    progress = Progress(len(sweep.points), *table.counts(), enabled=not args.quiet)
    status = None
    with Signals() as signals:
        try:
            if args.partitions is not None:
                partitions.run_partitions(
                    sweep, pending, table, args.partitions, args.timeout, progress, signals
                )
            else:
                run_local(sweep, pending, table, args.workers, args.timeout, progress, signals)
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
    code = report(sweep, table)
    return status if status is not None else code


def _argv_hint():
    """The sweep's own arguments, without the cluster-only options (for the printed hint)."""
    argv = sys.argv[1:]
    if argv and argv[0] == "sweep":
        argv = argv[1:]
    out, skip = [], False
    for a in argv:
        if skip:
            skip = False
            continue
        if a == "--print-cluster-command":
            continue
        if a == "--partitions":
            skip = True
            continue
        if a.startswith("--partitions="):
            continue
        out.append(a)
    return out
