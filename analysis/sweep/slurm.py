# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The Slurm backend of the sweep (`python3 -m analysis sweep ... --slurm`): one array job per
submission whose tasks each run a batch of points, status from the points' markers and the
scheduler, resubmission of failed and missing points; and the array task itself,
`python3 -m analysis.sweep.slurm run JOBDIR TASK` (run by the job script, not by hand), which
runs its points on the local backend's runner.

Layout: DIR/slurm/jobN/ holds job.sh (from templates/slurm_array.sh), batches.json (per array
task the points, their estimated seconds, timeouts and engine commands), job_id once submitted,
and logs/task-K.out. Locks in DIR/slurm/locks/ keep two tasks from running one point at once."""

import fcntl
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from analysis import cost
from analysis.paths import REPO
from analysis.progress import Progress
from analysis.sweep import core, local, store
from analysis.sweep.grid import UsageError

TEMPLATE = Path(__file__).parent / "templates" / "slurm_array.sh"
# the sweep command's modes that this backend runs
MODES = ("write", "submit", "status", "resubmit")
# A task's time limit is the sum of its points' timeouts (cost.timeout, or --timeout) plus
# TASK_MARGIN, so that the tool, not Slurm, ends a slow point and records it; with
# --retry-step-limit each point's timeout counts for every run it may need (its retries run at
# a half, a quarter ... of the step: twice, four times ... the steps).
TASK_MARGIN = 300.0
# Job states in which a task may still run its points (squeue / scontrol / sacct names).
LIVE = {
    "PENDING",
    "RUNNING",
    "CONFIGURING",
    "COMPLETING",
    "REQUEUED",
    "REQUEUE_HOLD",
    "REQUEUE_FED",
    "RESIZING",
    "SUSPENDED",
    "SIGNALING",
    "STAGE_OUT",
    "STOPPED",
}
STATES = ("done", "failed", "running", "pending", "missing")


class SlurmError(Exception):
    """Slurm is not there or refused a command: reported with its message, exit status 1."""


@dataclass(frozen=True)
class Options:
    """How the array job is written; a bad value is a UsageError naming the sweep command's
    option it comes from."""

    task_work: float = 1800.0  # target seconds of work per array task
    max_running: int = None  # the %M of --array=0-N%M
    time_limit: str = None  # overrides the estimated per-task limit (Slurm syntax)
    partition: str = None
    account: str = None
    qos: str = None
    sbatch: tuple = ()  # further #SBATCH options, e.g. --mem=2G
    setup: tuple = ()  # shell lines before the run, e.g. module load openmpi
    srun: tuple = ("srun",)  # launcher of R > 1 ranks inside a task

    def __post_init__(self):
        if not self.task_work > 0:
            raise UsageError("--task-work must be positive (seconds of work per array task)")
        if self.max_running is not None and self.max_running < 1:
            raise UsageError("--max-running must be at least 1")
        if self.time_limit is not None and not re.fullmatch(
            r"(\d+-)?\d+(:\d+){0,2}", self.time_limit
        ):
            raise UsageError(
                f"--time-limit {self.time_limit}: a Slurm time (MINUTES, HH:MM:SS or D-HH:MM:SS)"
            )
        for line in self.sbatch:
            if not line.startswith("-") or "\n" in line:
                raise UsageError(f"--sbatch {line!r}: one sbatch option such as --mem=2G")


# ---------------------------------------------------------------------------------------------
# Batches and time limits (pure)


def make_batches(estimates: dict, target: float) -> list:
    """{point: seconds} -> lists of points with about `target` seconds of work each: as many
    batches as the work needs (a point longer than the target counts as one batch of its own),
    filled longest point first into the lightest batch, so that their loads differ by at most
    one point. Each batch lists its points longest first; batch 0 holds the longest point."""
    order = sorted(estimates, key=lambda i: -estimates[i])
    work = sum(min(e, target) for e in estimates.values())
    n = max(1, min(len(order), math.ceil(work / target - 1e-9)))
    loads, batches = [0.0] * n, [[] for _ in range(n)]
    for i in order:
        k = min(range(n), key=lambda j: (loads[j], j))
        batches[k].append(i)
        loads[k] += estimates[i]
    return [b for b in batches if b]


def point_timeout(estimate: float, timeout=None) -> float:
    """The point's own timeout: --timeout if given, else cost.timeout of its estimate."""
    return timeout if timeout is not None else cost.timeout(estimate)


def runs_factor(retry_step_limit: bool) -> int:
    """How many first runs' worth of time a point may take: 1, or with the retries at a smaller
    dt 1 + 2 + 4 + ... (core.RETRIES of them)."""
    return 2 ** (core.RETRIES + 1) - 1 if retry_step_limit else 1


def slurm_time(seconds: float) -> str:
    """Seconds as a Slurm time limit D-HH:MM:SS, rounded up to whole minutes."""
    minutes = max(1, math.ceil(seconds / 60.0))
    d, rest = divmod(minutes, 24 * 60)
    return f"{d}-{rest // 60:02d}:{rest % 60:02d}:00"


def array_spec(ntasks: int, max_running=None) -> str:
    return f"0-{ntasks - 1}" + (f"%{max_running}" if max_running else "")


# ---------------------------------------------------------------------------------------------
# Writing and submitting a job


def srun_prefix(opts: Options, ranks: int) -> list:
    return [*opts.srun, f"--ntasks={ranks}", "--cpus-per-task=1", "--kill-on-bad-exit=1"]


def render(template: str, fields: dict) -> str:
    text = template
    for k, v in fields.items():
        text = text.replace(f"@{k}@", v)
    left = re.findall(r"@[A-Z]+@", text)
    if left:
        raise ValueError(f"{TEMPLATE}: no value for {', '.join(left)}")
    return re.sub(r"\n{2,}", "\n", text)


def write_job(
    sweep,
    points,
    opts: Options,
    timeout=None,
    retry_failed=False,
    rate=None,
    retry_step_limit=False,
) -> Path:
    """DIR/slurm/jobN with batches.json and job.sh for the given points (not submitted)."""
    estimates = {p.index: sweep.estimate(p, rate) for p in points}
    by_index = {p.index: p for p in points}
    batches = make_batches(estimates, opts.task_work)
    jobdir = store.next_job_dir(sweep.out / "slurm")
    (jobdir / "logs").mkdir(parents=True)
    srun = srun_prefix(opts, sweep.ranks)
    tasks, limits = [], []
    for batch in batches:
        entries = []
        for i in batch:
            p = by_index[i]
            entries.append(
                {
                    "point": i,
                    "dir": p.name,
                    "estimate": round(estimates[i], 1),
                    "timeout": round(point_timeout(estimates[i], timeout), 1),
                    "command": local.point_command(sweep, p, sweep.point_dir(p), srun),
                }
            )
        tasks.append(entries)
        runs = runs_factor(retry_step_limit)
        limits.append(sum(e["timeout"] for e in entries) * runs + TASK_MARGIN)
    store.atomic_json(
        jobdir / "batches.json",
        {
            "sweep": str(sweep.out),
            "retry_failed": retry_failed,
            "retry_step_limit": retry_step_limit,
            "srun": srun,
            "rate": rate,
            "created": time.strftime("%Y-%m-%dT%H:%M:%S"),
            "batches": tasks,
        },
    )
    sbatch = [
        f"--{k}={v}"
        for k, v in (("partition", opts.partition), ("account", opts.account), ("qos", opts.qos))
        if v
    ]
    environment = [
        f"export {k}={shlex.quote(v)}"
        for k, v in sorted(os.environ.items())
        if k.startswith("SAWTOOTH_")
    ]
    script = render(
        TEMPLATE.read_text(),
        {
            "NAME": f"sawtooth-{sweep.out.name}",
            "ARRAY": array_spec(len(tasks), opts.max_running),
            "NTASKS": str(sweep.ranks),
            "TIME": opts.time_limit or slurm_time(max(limits)),
            "LOGS": str(jobdir / "logs"),
            "SBATCH": "\n".join(f"#SBATCH {o}" for o in [*sbatch, *opts.sbatch]),
            "SETUP": "\n".join(opts.setup),
            "ENVIRONMENT": "\n".join(environment),
            "REPO": shlex.quote(str(REPO)),
            "PYTHON": shlex.quote(sys.executable),
            "JOBDIR": shlex.quote(str(jobdir)),
        },
    )
    store.atomic_write(jobdir / "job.sh", script)
    os.chmod(jobdir / "job.sh", 0o755)
    return jobdir


def _slurm(cmd, what):
    """Runs a Slurm client command (SlurmError if it is not installed)."""
    if shutil.which(cmd[0]) is None:
        raise SlurmError(
            f"{what}: {cmd[0]} not found (no Slurm client on this machine; set "
            "SLURM_CONF if the cluster's configuration is elsewhere)"
        )
    proc = subprocess.run(
        cmd, capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=120
    )
    return proc


def submit(jobdir: Path) -> str:
    """sbatch --parsable job.sh; the job id, also written to jobdir/job_id."""
    proc = _slurm(["sbatch", "--parsable", str(jobdir / "job.sh")], "submitting")
    if proc.returncode != 0:
        raise SlurmError(
            f"sbatch refused {jobdir / 'job.sh'} (exit status {proc.returncode}): "
            f"{proc.stderr.strip() or proc.stdout.strip()}"
        )
    job_id = proc.stdout.strip().split(";")[0]
    if not job_id.isdigit():
        raise SlurmError(f"sbatch --parsable printed {proc.stdout.strip()!r}, not a job id")
    store.atomic_write(jobdir / "job_id", job_id + "\n")
    return job_id


# ---------------------------------------------------------------------------------------------
# Jobs, scheduler states, point states


@dataclass
class Job:
    dir: Path
    id: str  # None while not submitted
    retry_failed: bool
    batches: list

    def task_of(self) -> dict:
        return {e["point"]: k for k, b in enumerate(self.batches) for e in b}


def jobs_of(out: Path) -> list:
    """The sweep's array jobs, oldest first."""
    found = []
    for d in (out / "slurm").glob("job*"):
        meta = store.read_json(d / "batches.json")
        if meta is None or not d.name[3:].isdigit():
            continue
        jid = (d / "job_id").read_text().strip() if (d / "job_id").exists() else None
        found.append(Job(d, jid, meta.get("retry_failed", False), meta["batches"]))
    return sorted(found, key=lambda j: int(j.dir.name[3:]))


def _state_word(text):
    return text.split()[0].rstrip("+") if text.strip() else "UNKNOWN"


def scheduler_states(job_ids) -> dict:
    """{(job id, array task): state} from squeue (queued and running tasks), then sacct where
    accounting is enabled, else scontrol (finished tasks while slurmctld remembers them)."""
    ids = [j for j in job_ids if j]
    states = {}
    if not ids:
        return states
    proc = _slurm(["squeue", "-h", "-r", "-j", ",".join(ids), "-o", "%F|%K|%T"], "status")
    if proc.returncode == 0:
        for line in proc.stdout.splitlines():
            parts = line.strip().split("|")
            if len(parts) == 3 and parts[1].isdigit():
                states[parts[0], int(parts[1])] = _state_word(parts[2])
    elif "Invalid job id" not in proc.stderr:
        raise SlurmError(f"squeue failed: {proc.stderr.strip()}")
    if shutil.which("sacct"):
        acct = subprocess.run(
            ["sacct", "-n", "-X", "-P", "-j", ",".join(ids), "-o", "JobID,State"],
            capture_output=True,
            text=True,
            stdin=subprocess.DEVNULL,
            timeout=120,
        )
        if acct.returncode == 0 and "disabled" not in acct.stderr + acct.stdout:
            for line in acct.stdout.splitlines():
                m = re.match(r"^(\d+)_(\d+)\|(.*)$", line.strip())
                if m:
                    states.setdefault((m.group(1), int(m.group(2))), _state_word(m.group(3)))
            return states
    for jid in ids:
        show = _slurm(["scontrol", "show", "job", "-o", jid], "status")
        for line in show.stdout.splitlines():
            f = dict(w.split("=", 1) for w in line.split() if "=" in w)
            if f.get("ArrayJobId") == jid and f.get("ArrayTaskId", "").isdigit():
                states.setdefault((jid, int(f["ArrayTaskId"])), _state_word(f["JobState"]))
    return states


def point_states(sweep, records: dict, jobs: list, states: dict) -> dict:
    """{point index: (state, job, task)}, state one of STATES. A point queued in a live task is
    pending (or running, once the task has started it); otherwise its marker decides; a point
    with neither is missing (never submitted, or its task was cancelled, timed out or lost)."""
    last = {}
    for job in jobs:
        for i, k in job.task_of().items():
            last[i] = (job, k)
    result = {}
    for p in sweep.points:
        rec = records.get(p.index)
        job, k = last.get(p.index, (None, None))
        live = job is not None and states.get((job.id, k)) in LIVE
        tag = f"{job.id}_{k}" if job is not None else None
        will_run = rec is None or (
            rec["status"] == "failed" and job.retry_failed and rec.get("slurm_job") != tag
        )
        if live and will_run:
            info = store.read_json(sweep.point_dir(p) / "point.json") or {}
            running = states[job.id, k] == "RUNNING" and info.get("slurm_job") == tag
            result[p.index] = ("running" if running else "pending", job, k)
        elif rec is not None:
            result[p.index] = ("done" if rec["status"] == "ok" else "failed", job, k)
        else:
            result[p.index] = ("missing", job, k)
    return result


def current_states(sweep, records, need_scheduler=True):
    jobs = jobs_of(sweep.out)
    submitted = [j.id for j in jobs if j.id]
    if submitted and (need_scheduler or shutil.which("squeue")):
        states = scheduler_states(submitted)
    else:
        states = {}
    return jobs, states, point_states(sweep, records, jobs, states)


def live_jobs(out: Path) -> list:
    """Job ids of the sweep's array jobs with tasks still queued or running."""
    jobs = [j for j in jobs_of(out) if j.id]
    if not jobs or shutil.which("squeue") is None:
        return []
    states = scheduler_states([j.id for j in jobs])
    return sorted({jid for (jid, _), s in states.items() if s in LIVE})


def refuse_live(out: Path):
    """UsageError while an array job of the sweep in out is queued or running: a run elsewhere
    (the local path) would wipe the points it runs. Without a scheduler to ask, none is."""
    try:
        live = live_jobs(out)
    except SlurmError:
        live = []
    if live:
        raise UsageError(
            f"Slurm job(s) {', '.join(live)} of this sweep are still queued or running: wait "
            "for them (--status) or scancel them before running it here"
        )


# ---------------------------------------------------------------------------------------------
# The sweep command's Slurm modes


def print_status(sweep, jobs, states, points, stream=sys.stdout) -> int:
    counts = {s: sum(1 for v in points.values() if v[0] == s) for s in STATES}
    print(
        f"sweep {sweep.out}: {len(sweep.points)} points: "
        + ", ".join(f"{counts[s]} {s}" for s in STATES),
        file=stream,
    )
    for job in jobs:
        tasks = {}
        for k in range(len(job.batches)):
            s = states.get((job.id, k), "UNKNOWN" if job.id else "NOT SUBMITTED")
            tasks[s] = tasks.get(s, 0) + 1
        print(
            f"  {job.dir.name} (job {job.id or '-'}): {len(job.batches)} tasks: "
            + ", ".join(f"{n} {s}" for s, n in sorted(tasks.items())),
            file=stream,
        )
    by_name = {p.index: p for p in sweep.points}
    for state in ("running", "failed", "missing"):
        names = [by_name[i].name for i, v in sorted(points.items()) if v[0] == state]
        if names:
            print(f"{state}: {' '.join(names)}", file=stream)
    # what the summaries of unfinished points say of their engine processes
    for i, v in sorted(points.items()):
        run = store.run_state(sweep.point_dir(by_name[i])) if v[0] != "done" else None
        if run:
            print(f"  {by_name[i].name}: {run}", file=stream)
    if counts["failed"] or counts["missing"]:
        print("rerun them with the same sweep command and --resubmit", file=stream)
    if counts["failed"] or counts["missing"]:
        return 1
    return 0 if counts["done"] == len(sweep.points) else 3


def command(
    sweep, table, mode, opts: Options, timeout=None, retry_failed=False, retry_step_limit=False
) -> int:
    """The sweep command's Slurm mode, one of MODES: --slurm (write), --slurm --submit (submit),
    --status, --resubmit; the table of markers is already loaded."""
    try:
        if mode == "status":
            jobs, states, points = current_states(sweep, table.records)
            return print_status(sweep, jobs, states, points)
        submit_now = mode in ("submit", "resubmit")
        jobs, states, points = current_states(sweep, table.records, need_scheduler=submit_now)
        wanted = {"missing", "failed"} if mode == "resubmit" else {"missing"}
        if retry_failed:
            wanted.add("failed")
        todo = [p for p in sweep.points if points[p.index][0] in wanted]
        if not todo:
            busy = sum(1 for v in points.values() if v[0] in ("pending", "running"))
            print(
                "nothing to submit: every point is done"
                + (" or failed" if "failed" not in wanted else "")
                + (f" ({busy} still queued or running)" if busy else ""),
                file=sys.stderr,
            )
            return core.report(sweep, table)
        rate = sweep.measured_rate(table.records)
        jobdir = write_job(
            sweep,
            todo,
            opts,
            timeout,
            retry_failed="failed" in wanted,
            rate=rate,
            retry_step_limit=retry_step_limit,
        )
        batches = store.read_json(jobdir / "batches.json")["batches"]
        work = max(sum(e["estimate"] for e in b) for b in batches)
        print(
            f"{jobdir / 'job.sh'}: {len(todo)} points in {len(batches)} array tasks of at "
            f"most {work:.0f} s estimated work each (target {opts.task_work:g} s"
            + ("; speed measured on this sweep's finished points" if rate else "")
            + ")"
        )
        if submit_now:
            print(f"submitted: job {submit(jobdir)}")
        else:
            print(
                "submit it with --submit (the job id goes to job_id, for --status), or by "
                f"hand: cd {shlex.quote(str(jobdir))} && sbatch --parsable job.sh > job_id"
            )
        return 0
    except SlurmError as e:
        print(f"sweep: error: {e}", file=sys.stderr)
        return 1


# ---------------------------------------------------------------------------------------------
# The array task


def run_task(jobdir: Path, task: int) -> int:
    """Runs the points of one batch one after another: each is skipped if it has a marker (or
    another task holds its lock), else run exactly as the local path runs it, with its own
    timeout and marker. Exit status 0 if every point ran ok, 1 if one failed, 128 + signal when
    scancel (or the time limit) stopped the task: the point it was running gets no marker."""
    job = store.read_json(jobdir / "batches.json")
    if job is None or not 0 <= task < len(job["batches"]):
        print(f"{jobdir}: no batch {task}", file=sys.stderr)
        return 2
    sweep = core.Sweep.load(Path(job["sweep"]))
    tag = f"{os.environ.get('SLURM_ARRAY_JOB_ID', 'local')}_{task}"
    by_index = {p.index: p for p in sweep.points}
    locks = sweep.out / "slurm" / "locks"
    locks.mkdir(parents=True, exist_ok=True)
    todo, held = [], []
    entries = {e["point"]: e for e in job["batches"][task]}
    for i, e in entries.items():
        p = by_index[i]
        if p.name != e["dir"]:
            raise RuntimeError(f"{jobdir}: point {i} is {p.name} in the sweep, {e['dir']} here")
        lock = open(locks / f"{p.name}.lock", "w")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            print(f"{p.name}: skipped (another task runs it)", flush=True)
            continue
        held.append(lock)
        pdir = sweep.point_dir(p)
        rec = store.load_marker(p, pdir) if pdir.exists() else None
        stiff = (
            rec is not None
            and job.get("retry_step_limit")
            and not rec.get("retries")
            and sweep.retry_params(p, rec) is not None
        )
        again = job["retry_failed"] or stiff
        if rec is not None and (rec["status"] == "ok" or not again or rec.get("slurm_job") == tag):
            print(f"{p.name}: skipped (already {rec['status']})", flush=True)
            continue
        todo.append(p)
    print(
        f"task {tag} on {os.uname().nodename}: {len(todo)} of {len(entries)} points to run",
        flush=True,
    )
    table = sweep.table(tables=False, stamp={"slurm_job": tag})
    progress = Progress(len(todo), stream=sys.stdout, label=f"task {task}", tty=False)
    with local.Signals() as signals:
        try:
            local.run_local(
                sweep,
                todo,
                table,
                1,
                {i: entries[i]["timeout"] for i in entries},
                progress,
                signals,
                commands={i: entries[i]["command"] for i in entries},
                point_info={"slurm_job": tag},
                retry_step_limit=job.get("retry_step_limit", False),
                mpi=job.get("srun"),
            )
        except local.Interrupted as e:
            print(
                f"task {tag}: stopped by signal {e.signum}; the point it ran has no marker "
                "(--resubmit runs it again)",
                flush=True,
            )
            return 128 + e.signum
        finally:
            progress.close()
    failed = [table.records[p.index] for p in todo if table.records[p.index]["status"] != "ok"]
    for r in failed:
        print(f"failed: {r['dir']}: {r['reason']}: {r.get('error', '')}", flush=True)
    print(f"task {tag}: {len(todo) - len(failed)} ok, {len(failed)} failed", flush=True)
    return 1 if failed else 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 3 or argv[0] != "run" or not argv[2].isdigit():
        print(
            "usage: python3 -m analysis.sweep.slurm run JOBDIR TASK (run by the job script of "
            "python3 -m analysis sweep --slurm)",
            file=sys.stderr,
        )
        return 2
    return run_task(Path(argv[1]).resolve(), int(argv[2]))


if __name__ == "__main__":
    sys.exit(main())
