#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Benchmark: one sweep point end to end, process start to finished summary, on each engine. The
point is the paper's protocol at the deck's defaults (s = 20, f = 0.5, 1000 cycles, strata on)
at each layer thickness h, run the way a sweep runs it (the harness's command, screen off, no
restart files where the decks can be asked). The engines run one after another, one core each,
interleaved over --rounds rounds (the order reversed every other round) so that the ratios are
measured side by side on a shared machine; --baseline adds another build of the launcher.
Printed per engine and h: the wall time and the CPU time of the process (its children included:
mpirun, the plugin's loader), and both as ratios to the kernel, median [min, max] over rounds."""

import argparse
import resource
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines, parameters  # noqa: E402
from bench.timing import spread  # noqa: E402


def child_cpu() -> float:
    """CPU time (user + system) of the finished children of this process so far, in s."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def one_point(engine: engines.Engine, h: int, cycles: int, out: Path) -> tuple:
    """(wall s, CPU s) of one point run as a sweep runs it."""
    params = {"h": h, "cycles": cycles, **parameters.no_restarts(engine)}
    cmd = engine.scene_command(params, out, screen=False)
    out.mkdir(parents=True)
    cpu0, t0 = child_cpu(), time.perf_counter()
    engines.execute(cmd, out, timeout=3600).check()
    return time.perf_counter() - t0, child_cpu() - cpu0


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--h", type=int, nargs="+", default=[4, 10, 16], help="layer thicknesses")
    ap.add_argument(
        "--engines",
        nargs="+",
        default=["launcher", "plugin:2025", "reference"],
        help="engine names (analysis.engines.NAMES); the ratios are to 'reference'",
    )
    ap.add_argument("--cycles", type=int, default=1000, help="run length in base cycles")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument(
        "--baseline",
        metavar="LAUNCHER",
        help="another build of lmp_sawtooth (e.g. main's), run in the same rounds as 'baseline'",
    )
    args = ap.parse_args()
    if args.rounds < 1 or args.cycles < 1:
        ap.error("--rounds and --cycles must be at least 1")
    if args.baseline and not Path(args.baseline).is_file():
        ap.error(f"--baseline {args.baseline}: no such file")
    names = list(
        dict.fromkeys(args.engines + ["reference"] + (["baseline"] if args.baseline else []))
    )
    chosen = {n: engines.get(n) for n in names if n != "baseline"}
    if args.baseline:
        chosen["baseline"] = engines.Launcher(args.baseline)
    missing = {n: e.missing() for n, e in chosen.items() if e.missing()}
    if missing:
        sys.exit(
            "engines that cannot run here: " + "; ".join(f"{n}: {m}" for n, m in missing.items())
        )
    times = {(n, h): [] for n in names for h in args.h}
    with tempfile.TemporaryDirectory(prefix="bench-point-") as tmp:
        for r in range(args.rounds):
            order = names if r % 2 == 0 else names[::-1]
            for h in args.h:
                for n in order:
                    out = Path(tmp) / f"{n.replace(':', '-')}-h{h}-r{r}"
                    times[n, h].append(one_point(chosen[n], h, args.cycles, out))
    print(f"one point end to end, s = 20, f = 0.5, {args.cycles} cycles, {args.rounds} rounds")
    print(
        f"{'h':>3} {'engine':<12} {'wall s':>16} {'CPU s':>16} {'wall / kernel':>20} {'CPU / kernel':>20}"
    )
    for h in args.h:
        ref = times["reference", h]
        for n in names:
            t = times[n, h]
            wall = [a[0] / b[0] for a, b in zip(t, ref)]
            cpu = [a[1] / b[1] for a, b in zip(t, ref)]
            print(
                f"{h:>3} {n:<12} {spread([x[0] for x in t]):>16} {spread([x[1] for x in t]):>16} "
                f"{spread(wall):>20} {spread(cpu):>20}"
            )


if __name__ == "__main__":
    main()
