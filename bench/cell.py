#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Benchmark of the 3D cell (docs/cell.md) against the 2D scene on the launcher: the scene deck
at h = 4 (s = 20, f = 0.5) in 2D and as the cell with walls at gap 2 and gap 4 (and, with
--baseline, the 2D scene on another lmp_sawtooth, e.g. a build without the cell), all from the
initial grid, interleaved over rounds in one program run. Reported: the CPU time per grain-step
(loop time x LAMMPS's CPU share, median over rounds) and its ratio to the 2D scene's."""

import argparse
import re
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines  # noqa: E402
from bench.timing import cpu_share, loop_time  # noqa: E402

VARIANTS = {
    "2D scene": {},
    "cell, walls, gap 2": dict(dimension=3, cell="walls", gap=2),
    "cell, walls, gap 4": dict(dimension=3, cell="walls", gap=4),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cycles", type=int, default=10)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--h", type=int, default=4)
    ap.add_argument("--baseline", help="another lmp_sawtooth: its 2D scene joins the runs")
    a = ap.parse_args()
    runs = {name: (engines.get("launcher"), v) for name, v in VARIANTS.items()}
    if a.baseline:
        runs["2D scene, baseline"] = (engines.Launcher(a.baseline), {})
    times = {name: [] for name in runs}
    grains = {}
    common = dict(h=a.h, cycles=a.cycles, equilibrate=0, blocks=1, restarts="none")
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(a.rounds):
            for k, (name, (engine, v)) in enumerate(runs.items()):
                out = Path(tmp) / f"r{r}-{k}"
                res = engine.run_deck(
                    engines.SCENE_DECK,
                    out,
                    variables={"inputs": engines.INPUTS, "out": out, **common, **v},
                ).check()
                grains[name] = int(re.search(r"grains = (\d+)", res.stdout).group(1))
                steps = int(
                    re.findall(r"Loop time of [0-9.eE+-]+ on \d+ procs for (\d+)", res.stdout)[-1]
                )
                cpu = loop_time(res.stdout) * cpu_share(res.stdout)
                times[name].append(cpu / (steps * grains[name]))
    ref = statistics.median(times["2D scene"])
    print(f"h = {a.h}, {a.cycles} cycles, median of {a.rounds} rounds (CPU time per grain-step)")
    for name, t in times.items():
        m = statistics.median(t)
        print(
            f"  {name:22s} {grains[name]:5d} grains  {1e6 * m:7.3f} us per grain-step  "
            f"ratio to the 2D scene {m / ref:5.2f} [{min(t) / ref:.2f}, {max(t) / ref:.2f}]"
        )


if __name__ == "__main__":
    main()
