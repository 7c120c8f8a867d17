# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis sweep: the command line of the sweep. It reads the options, makes the
sweep through the core with plain values and hands it to one backend (local, partitions, slurm);
the whole manual is docs/cluster.md."""

import argparse
import shlex
import sys

from analysis import engines, paths, precision, replicas
from analysis.sweep import core, grid, local, partitions, slurm
from analysis.sweep.grid import EXIT_BAD_INPUT, UsageError

DESCRIPTION = """\
A grid of scene runs over any deck variables (inputs/parameters.lmp), resumable, on N workers,
as one multi-partition LAMMPS job, or as Slurm array jobs. The points are the Cartesian product
of the --grid variables (NAME=START:STOP:STEP inclusive, or NAME=a,b,c); --set gives values
common to every point. Rerunning the same command resumes; bad input stops with exit status 2
before anything starts; the exit status is 1 if a point failed or is left unfinished.

    python3 -m analysis sweep --grid f=0.3:0.7:0.1 s=5,10,20,40 \\
        --set h=4 cycles=200 equilibrate=20 blocks=10 --workers 2 --out runs/fs-h4

The manual (the layout of --out, resuming, failures, the multi-partition and Slurm modes):
docs/cluster.md."""


def add_parser(sub):
    d = sub.add_parser(
        "sweep",
        help="run a resumable grid of scenes over deck variables",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_assignments(
        d, "--grid", "grid variables: NAME=START:STOP:STEP (inclusive) or NAME=a,b,c", "NAME=SPEC"
    )
    add_assignments(d, "--set", "values common to all points")
    d.add_argument(
        "--engine",
        type=engines.argument,
        default="launcher",
        help="launcher | plugin | plugin:YEAR | reference",
    )
    d.add_argument("--np", type=int, default=1, help="MPI ranks per point (LAMMPS engines)")
    d.add_argument("--workers", type=int, default=1, help="points run side by side")
    d.add_argument(
        "--timeout",
        type=float,
        default=None,
        help="seconds allowed per point (default: 3 x its estimated cost + 60 s, analysis/cost.py)",
    )
    d.add_argument(
        "--out",
        required=True,
        type=paths.caller_path,
        help="sweep directory (runs/NAME; relative to the current directory)",
    )
    add_precision_options(d)
    d.add_argument("--retry-failed", action="store_true", help="run failed points again")
    d.add_argument(
        "--retry-step-limit",
        action="store_true",
        help=f"a point that stops with [step_limit] runs again at half its dt (up to "
        f"{core.RETRIES} times); results.csv gives the dt used and why (column retry)",
    )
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
    c = d.add_argument_group("Slurm array jobs (docs/cluster.md, On a Slurm cluster)")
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


def add_assignments(parser, flag, help, metavar="NAME=VALUE"):
    """An option of deck variables, NAME=VALUE words (the sweep's --grid and --set, the point
    command's --set), given once or more, each time with one or more words; read by assigned."""
    parser.add_argument(flag, nargs="+", action="append", default=[], metavar=metavar, help=help)


def assigned(groups, flag) -> list:
    """The words of an add_assignments option (its groups, one per use) as [(name, value text)]
    (grid.assignments: UsageError for a word that is no deck variable's NAME=VALUE)."""
    return grid.assignments([word for group in groups for word in group], flag)


def add_precision_options(parser, replicas_default=None):
    """The options of replicas and of runs that stop at a target error (the sweep's, reproduce's
    and the point command's; docs/errors.md, Runs that stop at a target)."""
    g = parser.add_argument_group(
        "replicas and target errors (docs/errors.md: how the point's error is made)"
    )
    g.add_argument(
        "--replicas",
        type=int,
        default=replicas_default,
        metavar="R",
        help="run each point as R replicas (seeds derived from its seed), its value and error "
        f"from their combination (default 1; {precision.REPLICAS} with --target-error)",
    )
    g.add_argument(
        "--target-error",
        type=float,
        default=None,
        metavar="E",
        help="run each point until the error of its overall flow is at most E (sigma/tau), "
        "its replicas continued or more of them added, each at most --max-cycles",
    )
    g.add_argument(
        "--target-level-error",
        type=float,
        default=None,
        metavar="E",
        help=f"with --target-error: also each level's flow (levels of {precision.LEVEL_MIN_GRAINS:g} "
        "or more grains) to an error of at most E",
    )
    g.add_argument(
        "--max-cycles",
        type=int,
        default=None,
        metavar="N",
        help=f"with --target-error: cycles per replica at most (default {precision.MAX_CYCLES})",
    )
    g.add_argument(
        "--max-replicas",
        type=int,
        default=None,
        metavar="N",
        help=f"with --target-error: replicas per point at most (default {precision.MAX_REPLICAS})",
    )


def precision_plan(args) -> replicas.Plan:
    """The replicas.Plan of the precision options (UsageError when they do not fit together;
    the values themselves are checked against each point by core.build_sweep)."""
    lone = [
        f"--{n.replace('_', '-')}"
        for n in ("target_level_error", "max_cycles", "max_replicas")
        if getattr(args, n) is not None
    ]
    if args.target_error is None:
        if lone:
            raise UsageError(f"{', '.join(lone)} need --target-error")
        if args.replicas is not None and args.replicas < 1:
            raise UsageError(f"--replicas {args.replicas}: must be at least 1")
        return replicas.Plan(replicas=args.replicas or 1)
    target = precision.Target(
        args.target_error,
        args.target_level_error,
        precision.MAX_CYCLES if args.max_cycles is None else args.max_cycles,
        precision.REPLICAS if args.replicas is None else args.replicas,
        precision.MAX_REPLICAS if args.max_replicas is None else args.max_replicas,
    )
    return replicas.Plan(target=target)


def slurm_mode(args):
    """The Slurm backend's mode the options ask for (one of slurm.MODES), or None."""
    if args.status:
        return "status"
    if args.resubmit:
        return "resubmit"
    if args.submit:
        return "submit"
    return "write" if args.slurm else None


def check_modes(args, engine: engines.Engine):
    """UsageError unless the backend options fit together (and the chosen backend can run)."""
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
    if args.partitions is not None:
        partitions.check(engine)
        if args.retry_step_limit:
            raise UsageError(
                "--retry-step-limit runs on the local and Slurm backends, not with --partitions"
            )


def slurm_options(args) -> slurm.Options:
    return slurm.Options(
        task_work=args.task_work,
        max_running=args.max_running,
        time_limit=args.time_limit,
        partition=args.partition,
        account=args.account,
        qos=args.qos,
        sbatch=tuple(args.sbatch),
        setup=tuple(args.setup),
        srun=tuple(shlex.split(args.srun)),
    )


def run(args):
    engine = engines.get(args.engine)
    mode = slurm_mode(args)
    try:
        check_modes(args, engine)
        opts = slurm_options(args) if mode else None
        sweep = core.build_sweep(
            args.out,
            engine,
            assigned(args.grid, "--grid"),
            assigned(args.set, "--set"),
            args.np,
            precision_plan(args),
        )
        reads_only = args.collect or mode in ("status", "resubmit")
        with core.opened(sweep, args.retry_failed, args.retry_step_limit, existing=reads_only) as (
            table,
            pending,
        ):
            if args.collect:
                return core.report(sweep, table)
            if mode:
                return slurm.command(
                    sweep,
                    table,
                    mode,
                    opts,
                    args.timeout,
                    args.retry_failed,
                    args.retry_step_limit,
                )
            slurm.refuse_live(sweep.out)
            if args.partitions is not None:
                # one timeout for every point of the job: the longest point's
                timeout = args.timeout or max(
                    sweep.timeouts(pending, sweep.measured_rate(table.records)).values(),
                    default=None,
                )
                if args.print_cluster_command:
                    return partitions.print_command(
                        sweep, table, pending, args.partitions, timeout, rerun_words()
                    )
                status = partitions.run(sweep, table, pending, args.partitions, timeout, args.quiet)
            else:
                status = local.run(
                    sweep,
                    table,
                    pending,
                    args.workers,
                    args.timeout,
                    args.quiet,
                    args.retry_step_limit,
                )
            code = core.report(sweep, table)
            return status if status is not None else code
    except UsageError as e:
        print(f"sweep: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT


def rerun_words():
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
