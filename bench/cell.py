#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Benchmark of the 3D cell (docs/cell.md) against the 2D scene on one engine: the scene at h = 4
(s = 20, f = 0.5) in 2D and as the cell with walls at gap 2 and gap 4, all from the initial grid,
interleaved over rounds in one program run (the order reversed every other round). Reported: the
CPU time per grain-step (median over rounds) and its ratio to the 2D scene's.

--engine launcher (the default): the scene deck on lmp_sawtooth, its CPU time the loop time x
LAMMPS's CPU share; --baseline another lmp_sawtooth (e.g. a build without the cell), whose 2D
scene joins the runs. --engine reference: the kernel (sawtooth-ref), its CPU time the process's;
--baseline another sawtooth-ref (e.g. main's), whose 2D scene and cell join the runs, each ratio
to its own 2D scene, with the speed-up of this build over it."""

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines, results  # noqa: E402
from bench.timing import cpu_share, loop_time  # noqa: E402

VARIANTS = {
    "2D scene": {},
    "cell, walls, gap 2": dict(dimension=3, cell="walls", gap=2),
    "cell, walls, gap 4": dict(dimension=3, cell="walls", gap=4),
}


def launcher_run(exe, variables, out):
    """One run of the scene deck on lmp_sawtooth exe (None: the build's): (grains, CPU time per
    grain-step)."""
    engine = engines.Launcher(exe) if exe else engines.get("launcher")
    res = engine.run_deck(
        engines.SCENE_DECK, out, variables={"inputs": engines.INPUTS, "out": out, **variables}
    ).check()
    grains = int(re.search(r"grains = (\d+)", res.stdout).group(1))
    steps = int(re.findall(r"Loop time of [0-9.eE+-]+ on \d+ procs for (\d+)", res.stdout)[-1])
    return grains, loop_time(res.stdout) * cpu_share(res.stdout) / (steps * grains)


def kernel_run(exe, variables, out):
    """One run of sawtooth-ref exe: (grains, the process's CPU time per grain-step)."""
    out.mkdir(parents=True, exist_ok=True)
    cmd = [str(exe)] + [f"--{k}={v}" for k, v in variables.items()] + [f"--out={out}"]
    with open(out / "stdout", "w+") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        _, status, usage = os.wait4(proc.pid, 0)
        log.seek(0)
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"{' '.join(cmd)} failed:\n{log.read()[-2000:]}")
    summary = results.Summary.load(out)
    return summary.grains, (usage.ru_utime + usage.ru_stime) / summary.grain_steps


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--engine", choices=("launcher", "reference"), default="launcher")
    ap.add_argument("--cycles", type=int, default=10)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--h", type=int, default=4)
    ap.add_argument("--baseline", help="another build of the engine (see above)")
    a = ap.parse_args()
    common = dict(h=a.h, cycles=a.cycles, equilibrate=0, blocks=1)
    runs = {}  # name: (build label, run function, executable, variables)
    if a.engine == "launcher":
        common["restarts"] = "none"
        for name, v in VARIANTS.items():
            runs[name] = ("", launcher_run, None, {**common, **v})
        if a.baseline:
            baseline = Path(a.baseline).resolve()  # the runs' cwd is their output directory
            runs["2D scene, baseline"] = ("baseline", launcher_run, baseline, common)
    else:
        common.update(s=20, f=0.5)
        builds = {"": Path(engines.paths()["reference"])}
        if a.baseline:
            builds["baseline"] = Path(a.baseline).resolve()
        for build, exe in builds.items():
            if not os.access(exe, os.X_OK):
                ap.error(f"{exe}: not an executable")
            for name, v in VARIANTS.items():
                label = f"{name}, {build}" if build else name
                runs[label] = (build, kernel_run, exe, {**common, **v})
    times = {name: [] for name in runs}
    grains = {}
    order = list(runs)
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(a.rounds):
            for name in order if r % 2 == 0 else order[::-1]:
                _, run, exe, variables = runs[name]
                out = Path(tmp) / f"r{r}-{order.index(name)}"
                grains[name], t = run(exe, variables, out)
                times[name].append(t)
    print(
        f"{a.engine}: h = {a.h}, {a.cycles} cycles, median of {a.rounds} rounds "
        "(CPU time per grain-step)"
    )
    for name, t in times.items():
        build = runs[name][0]
        own = "2D scene" if a.engine == "launcher" or not build else f"2D scene, {build}"
        ref = statistics.median(times[own])
        m = statistics.median(t)
        line = (
            f"  {name:32s} {grains[name]:5d} grains  {1e6 * m:7.4f} us per grain-step  "
            f"ratio to the 2D scene {m / ref:5.2f} [{min(t) / ref:.2f}, {max(t) / ref:.2f}]"
        )
        if a.engine == "reference" and build:
            mine = name[: -len(f", {build}")]
            line += f"  this build's speed-up {m / statistics.median(times[mine]):.2f}"
        print(line)


if __name__ == "__main__":
    main()
