#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Benchmark of the neighbour-list skin, the one default both engines share (docs/glossary.md):
the scene (s = 20, f = 0.5; h = 4 and h = 10) on the launcher and on the kernel at several skins,
interleaved over rounds; prints the CPU time of each run (user + system of the engine's process:
steadier than wall time on a shared machine), median over rounds, relative to skin 0.6."""

import argparse
import resource
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines  # noqa: E402


def child_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def timed(engine: engines.Engine, params, out) -> float:
    start = child_cpu()
    engine.run_scene(params, out).check()
    return child_cpu() - start


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--skins", type=float, nargs="+", default=[0.3, 0.45, 0.6])
    ap.add_argument("--heights", type=int, nargs="+", default=[4, 10])
    ap.add_argument("--engines", nargs="+", default=["launcher", "reference"])
    ap.add_argument("--cycles", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args(argv)
    times = {}
    chosen = {name: engines.get(name) for name in args.engines}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.rounds):
            for engine in args.engines:
                for h in args.heights:
                    for skin in args.skins:
                        params = dict(
                            s=20, h=h, cycles=args.cycles, equilibrate=0, blocks=1, skin=skin
                        )
                        out = Path(tmp) / f"{engine}_{h}_{skin}_{r}"
                        times.setdefault((engine, h, skin), []).append(
                            timed(chosen[engine], params, out)
                        )
    base = max(args.skins)
    print(f"CPU time of {args.cycles} cycles (s = 20, f = 0.5), median of {args.rounds} rounds")
    print(f"{'engine':>10s} {'h':>3s} {'skin':>5s} {'CPU s':>8s} {'vs skin ' + str(base):>13s}")
    for (engine, h, skin), t in sorted(times.items()):
        ratio = statistics.median(t) / statistics.median(times[(engine, h, base)])
        print(f"{engine:>10s} {h:3d} {skin:5.2f} {statistics.median(t):8.2f} {ratio:13.3f}")


if __name__ == "__main__":
    main()
