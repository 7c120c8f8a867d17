# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The sweep directory on disk: atomic writes, the definition (sweep.json), the points' markers
(done.json, failed.json) and the records they hold, the results table (results.csv,
profiles.csv) rebuilt from them, the lock of the directory, and the job directories of the
backends. Every file is written so that a sweep killed at any moment leaves either the old or
the whole new file. It takes plain values (the directory, the points, a definition) and calls
nothing above it."""

import csv
import fcntl
import io
import json
import math
import os
import socket
import time
from datetime import datetime, timezone
from contextlib import contextmanager
from pathlib import Path

from analysis import engines, results
from analysis.paths import REPO, SCENE_DECK
from analysis.sweep.grid import UsageError

RESULT_FIELDS = [
    "flow",
    "err",
    "blocks_done",
    "levels_used",
    "dt_used",
    "wall_time",
    "status",
    "retry",
    "error",
]
# the fields of a finished point's record that results.csv shows
MEASURED = ["flow", "err", "blocks_done", "levels_used", "dt_used"]
PROFILE_FIELDS = ["level", "z", "v", "err", "count", "density", "blocks_used"]
LOG_TAIL = 40
# A running engine rewrites its summary at least every 60 s (ENGINE_CONTRACT.md section 4): one
# not updated for this long is no longer running, or hangs.
STALE = 180.0


# ---------------------------------------------------------------------------------------------
# Files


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


def finite(data):
    """data with every non-finite number (an error estimate of one block: nan) as None, so that
    it is JSON (which has no NaN) and reads back as 'no value'."""
    if isinstance(data, float) and not math.isfinite(data):
        return None
    if isinstance(data, dict):
        return {k: finite(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [finite(v) for v in data]
    return data


def atomic_json(path, data):
    atomic_write(path, json.dumps(finite(data), indent=1, allow_nan=False) + "\n")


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


def point_dir(out: Path, point) -> Path:
    """The directory of a point (a core.Point) of the sweep in out."""
    return out / "points" / point.name


def next_job_dir(base: Path) -> Path:
    """base/jobN for the first N not taken (each job keeps its files, later jobs add to them)."""
    base.mkdir(parents=True, exist_ok=True)
    n = 1
    while (base / f"job{n}").exists():
        n += 1
    return base / f"job{n}"


# ---------------------------------------------------------------------------------------------
# The directory and its definition


def check_is_sweep(out: Path):
    """UsageError unless out holds a sweep (its sweep.json): the modes that read a sweep
    (--collect, --status, --resubmit) create nothing at a mistyped path."""
    if not (out / "sweep.json").is_file():
        raise UsageError(
            f"--out {out}: no sweep there (no {out / 'sweep.json'}): --collect, --status and "
            "--resubmit read an existing sweep directory; check the path"
        )


def check_existing(out: Path, definition: dict):
    """Refuses an out directory that holds something else than the sweep of this definition
    (UsageError)."""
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
    new = definition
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


def record_definition(out: Path, definition: dict, points: int, engine: engines.Engine):
    """sweep.json, once: the definition, the deck, the number of points, when, and what runs."""
    path = out / "sweep.json"
    if path.exists():
        return
    atomic_json(
        path,
        {
            "definition": definition,
            "deck": str(SCENE_DECK.relative_to(REPO)),
            "points": points,
            "created": time.strftime("%Y-%m-%dT%H:%M:%S"),
            "provenance": engine.provenance(),
        },
    )


@contextmanager
def locked(out: Path):
    """Holds out/.lock while the block runs: two sweeps cannot run into one directory (the lock
    file is not inherited by the engines: close-on-exec)."""
    with open(out / ".lock", "w") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise UsageError(f"another sweep is running into {out}")
        yield


# ---------------------------------------------------------------------------------------------
# Records and markers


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
        "dt_used": s.protocol["dt_used"],
        "levels": levels,
    }


def done_record(point, result: dict, wall_time: float) -> dict:
    return {
        "status": "ok",
        "point": point.index,
        "dir": point.name,
        "params": point.params,
        "wall_time": wall_time,
        **result,
    }


def failed_record(point, pdir: Path, reason: str, returncode=None, wall_time=None, ending=None):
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


def with_retries(rec: dict, run_params: dict, retries: list) -> dict:
    """A point's record with the runs that came before it: run_params (what its last run
    changed: a smaller dt), retries (the earlier runs' {dt, run_params, ending}) and retry, what
    results.csv says of them ('' when the point ran once)."""
    if not retries:
        return rec
    tried = ", ".join(r["dt"] for r in retries)
    note = f"stopped [step_limit] at dt = {tried}; run again at dt = {run_params['dt']}"
    return {**rec, "run_params": run_params, "retries": retries, "retry": note}


def run_state(pdir: Path, now=None, host=None):
    """What the summary of a point without a marker says of its run: None when there is no
    summary or its run is over; else "running (...)" while the process that writes it lives (on
    this host: its pid exists; elsewhere: the summary was updated within STALE seconds), or
    "dead (...)" when it is gone or silent."""
    try:
        s = results.Summary.load(pdir)
    except ValueError:
        return None
    if s.status != "running":
        return None
    proc = s.process
    if not proc:
        return "unknown (a running summary without its process: an engine that does not record it)"
    now = time.time() if now is None else now
    try:
        updated = datetime.fromisoformat(proc["updated"].replace("Z", "+00:00"))
        age = now - updated.replace(tzinfo=updated.tzinfo or timezone.utc).timestamp()
    except (KeyError, TypeError, ValueError):
        age = math.inf
    update = f"last update {age:.0f} s ago" if math.isfinite(age) else "no readable update time"
    where = f"pid {proc.get('pid')} on {proc.get('host')}, {update}"
    if proc.get("host") == (host or socket.gethostname()):
        try:
            os.kill(int(proc["pid"]), 0)
        except ProcessLookupError:
            return f"dead ({where}: the process is gone)"
        except (PermissionError, KeyError, TypeError, ValueError):
            pass
    if age > STALE:
        return f"dead ({where}: no update for more than {STALE:g} s)"
    return f"running ({where})"


def load_marker(point, pdir: Path):
    """The record of a finished point (done.json or failed.json matching its parameters)."""
    for name in ("done.json", "failed.json"):
        rec = read_json(pdir / name)
        if rec and rec.get("params") == point.params and rec.get("status") in ("ok", "failed"):
            return rec
    return None


def harvest(point, pdir: Path):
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


# ---------------------------------------------------------------------------------------------
# The results table


def result_row(point, rec) -> dict:
    """The row of results.csv of a point with its record (None: pending), with typed values:
    point, dir, the parameters (canonical strings), then RESULT_FIELDS (None where empty; the
    measured ones only for a finished point)."""
    row = {"point": point.index, "dir": point.name, **point.params, **dict.fromkeys(MEASURED)}
    if rec is None:
        return {**row, "wall_time": None, "status": "pending", "retry": "", "error": ""}
    error = ""
    if rec["status"] == "ok":
        row.update({k: rec.get(k) for k in MEASURED})
    else:
        error = rec.get("reason", "") + (": " + rec["error"] if rec.get("error") else "")
    return {
        **row,
        "wall_time": rec.get("wall_time"),
        "status": "ok" if rec["status"] == "ok" else "failed",
        "retry": rec.get("retry", ""),
        "error": error,
    }


def _fmt(x):
    if x is None:
        return ""
    if isinstance(x, float):
        return repr(x)
    return str(x)


class Table:
    """The records of all points of the sweep in out (its points in grid order, the names of
    their parameters); results.csv and profiles.csv rewritten atomically from them."""

    def __init__(self, out: Path, points, names, tables=True, stamp=None):
        """tables=False: markers only (a Slurm array task: other tasks write markers at the same
        time, the tables are rebuilt from all markers by --collect / --status); stamp: fields
        added to every record written (which Slurm task ran the point)."""
        self.out, self.points, self.names = out, list(points), list(names)
        self.records = {}
        self.tables = tables
        self.stamp = stamp or {}

    def counts(self):
        ok = sum(1 for r in self.records.values() if r["status"] == "ok")
        return ok, len(self.records) - ok

    def record(self, point, rec: dict, write_marker=True):
        pdir = point_dir(self.out, point)
        rec = finite({**rec, **self.stamp})  # as its marker reads back: no estimate is None
        if write_marker:
            atomic_json(pdir / ("done.json" if rec["status"] == "ok" else "failed.json"), rec)
        self.records[point.index] = rec
        self.write()

    def rows(self) -> list:
        """The rows of results.csv, one per point in grid order (result_row)."""
        return [result_row(p, self.records.get(p.index)) for p in self.points]

    def write(self):
        if not self.tables:
            return
        names = self.names
        res, prof = io.StringIO(), io.StringIO()
        rw, pw = csv.writer(res, lineterminator="\n"), csv.writer(prof, lineterminator="\n")
        columns = ["point", "dir"] + names + RESULT_FIELDS
        rw.writerow(columns)
        pw.writerow(["point"] + names + PROFILE_FIELDS)
        for p, row in zip(self.points, self.rows()):
            rw.writerow([_fmt(row[k]) for k in columns])
            rec = self.records.get(p.index)
            if rec is not None and rec["status"] == "ok":
                values = [p.params[n] for n in names]
                for lev in rec["levels"]:
                    pw.writerow([p.index] + values + [_fmt(lev[k]) for k in PROFILE_FIELDS])
        atomic_write(self.out / "results.csv", res.getvalue())
        atomic_write(self.out / "profiles.csv", prof.getvalue())
