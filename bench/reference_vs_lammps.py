#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Benchmark: the reference kernel against LAMMPS (launcher and plugin host) at steady state, the
regime a study spends its time in. For each layer thickness h (s = 20, f = 0.5, width 90) one
LAMMPS run settles the scene for --settle cycles and saves it (restart file and data file); then
every engine measures --cycles cycles from that same state, one core each, interleaved over
--rounds rounds (the order reversed every other round), so that the ratios are measured side by
side on a shared machine (--baseline adds another build of the launcher to the rounds). Printed
per engine: steps/s, grain-steps/s, the time ratio to the kernel (median [min, max] over rounds:
the noise) in wall time and in CPU time (the time each process had a core: steadier on a shared
machine), each engine's steps alone (LAMMPS's loop; the kernel's process less its fixed cost,
see kernel()), LAMMPS's own section breakdown and its neighbour-list build count, the kernel's
rebuild counts and fixed cost. Writes a plot of the cost per grain-step against the number of
grains."""

import argparse
import re
import resource
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import cost, engines, parameters  # noqa: E402
from bench.timing import (
    breakdown,
    cpu_share,
    format_breakdown,
    loop_time,  # noqa: E402
    neighbor_builds,
    spread,
)  # noqa: E402

DEFAULTS = parameters.defaults()
SCENE = {k: DEFAULTS[k] for k in ("s", "f", "width")}  # the deck's scene
DECK_HEAD = engines.DECK_HEAD

# the deck's own scene and dynamics, settled, then saved at a base minimum (a whole cycle)
SETTLE = (
    DECK_HEAD + "include ${inputs}/scene.lmp\ninclude ${inputs}/dynamics.lmp\n"
    "thermo ${nsteps}\nrun ${nsteps}\nwrite_restart settled.restart\n"
    "write_data settled.data nocoeff\n"
)
# what a user's run does from there: the deck's dynamics and measurement, clock restarted at 0
MEASURE = (
    DECK_HEAD + "read_restart ${state}\nreset_timestep 0\n"
    "include ${inputs}/dynamics.lmp\ninclude ${inputs}/measure.lmp\n"
    "thermo ${nsteps}\nrun ${nsteps}\n"
)


def lammps(engine: engines.Engine, h, cycles, state, cwd):
    res = engine.run_deck(
        MEASURE,
        cwd,
        variables=dict(SCENE, h=h, cycles=cycles, equilibrate=0, blocks=1, state=state, out=cwd),
    ).check()
    t = loop_time(res.stdout)
    return dict(
        time=t,
        cpu=t * cpu_share(res.stdout),
        sections=breakdown(res.stdout),
        builds=neighbor_builds(res.stdout),
    )


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def kernel_run(engine: engines.Engine, h, cycles, data, cwd):
    """(the finished run, its process's CPU time) of the kernel from the state in data."""
    before = child_cpu()
    res = engine.run_scene(
        dict(SCENE, h=h, cycles=cycles, equilibrate=0, blocks=1, from_data=data), cwd
    ).check()
    return res, child_cpu() - before


def kernel(engine: engines.Engine, h, cycles, data, cwd):
    """The kernel's steps, timed as LAMMPS's loop is: its wall time is the summary's (the steps
    alone); its CPU time is its process's less what does not grow with the run (the process's
    start, reading the state, the first lists and forces, the summary: 15-25 ms, a quarter of
    20 cycles at h = 4), which a run of one cycle from the same state measures:
    cpu(N) = F + N c and cpu(1) = F + c give N c = (cpu(N) - cpu(1)) N / (N - 1)."""
    res, cpu = kernel_run(engine, h, cycles, data, cwd)
    _, cpu_one = kernel_run(engine, h, 1, data, Path(cwd) / "one-cycle")
    rebuilt = re.search(r"rebuilt (\d+) \(grain-grain\) and (\d+) \(grain-base\)", res.stdout)
    return dict(
        time=res.summary().data["wall_time"],
        cpu=(cpu - cpu_one) * cycles / (cycles - 1),
        fixed=cpu_one - (cpu - cpu_one) / (cycles - 1),
        builds=f"{rebuilt.group(1)} grain-grain, {rebuilt.group(2)} grain-base",
    )


def plot(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for engine in ("reference", "launcher", "plugin"):
        pts = [(n, 1e9 * t / (n * steps)) for n, steps, e, t in rows if e == engine]
        if pts:
            ax.plot(
                *zip(*pts),
                "o-",
                label="sawtooth-ref (kernel)" if engine == "reference" else f"LAMMPS {engine}",
            )
    ax.set_xlabel(f"grains N (width {SCENE['width']:g}, h = N / {SCENE['width']:g})")
    ax.set_ylabel("ns per grain-step (CPU time, median over rounds)")
    ax.set_ylim(bottom=0)
    ax.set_title(f"steady state, s = {SCENE['s']}, f = {SCENE['f']}, one core")
    ax.legend()
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--h", type=int, nargs="+", default=[4, 8, 10, 16, 32])
    ap.add_argument("--settle", type=int, default=100, help="cycles to reach steady state")
    ap.add_argument("--cycles", type=int, default=20, help="measured cycles (at least 20)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--plot", default="runs/bench/cost_per_grain_step.png")
    ap.add_argument(
        "--baseline",
        metavar="LAUNCHER",
        help="another build of lmp_sawtooth (e.g. main's), timed in the same rounds as 'baseline'",
    )
    a = ap.parse_args()
    if a.cycles < 20:
        ap.error(f"--cycles {a.cycles}: a steady-state rate needs at least 20 measured cycles")
    if a.baseline and not Path(a.baseline).is_file():
        ap.error(f"--baseline {a.baseline}: no such file")
    lammps_engines = ["launcher"] + ([] if engines.get("plugin").missing() else ["plugin"])
    lammps_engines += ["baseline"] if a.baseline else []
    engine_order = ["reference"] + lammps_engines
    chosen = {e: engines.get(e) for e in engine_order if e != "baseline"}
    if a.baseline:
        chosen["baseline"] = engines.Launcher(a.baseline)
    steps = cost.steps({**DEFAULTS, "cycles": a.cycles})
    print(
        f"s = {SCENE['s']}, f = {SCENE['f']}, width {SCENE['width']:g}; settled {a.settle} "
        f"cycles, then {a.cycles} cycles "
        f"({steps} steps) measured; {a.rounds} interleaved rounds, one core each"
    )
    if "plugin" not in lammps_engines:
        print("(no PLUGIN host configured: plugin mode left out)")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for h in a.h:
            base = Path(tmp) / f"h{h}"
            chosen["launcher"].run_deck(
                SETTLE,
                base / "settle",
                variables=dict(
                    SCENE, h=h, cycles=a.settle, equilibrate=0, blocks=1, out=base / "settle"
                ),
            ).check()
            state, data = base / "settle" / "settled.restart", base / "settle" / "settled.data"
            runs = {e: [] for e in engine_order}
            for r in range(a.rounds):
                for e in engine_order if r % 2 == 0 else engine_order[::-1]:
                    cwd = base / f"{e}-{r}"
                    runs[e].append(
                        kernel(chosen[e], h, a.cycles, data, cwd)
                        if e == "reference"
                        else lammps(chosen[e], h, a.cycles, state, cwd)
                    )
            grains = cost.grains({**SCENE, "h": h})
            ref = runs["reference"]
            print(f"\nh = {h}: {grains} grains")
            for e in engine_order:
                cpu = statistics.median(x["cpu"] for x in runs[e])
                rows.append((grains, steps, e, cpu))
                ratio = (
                    ""
                    if e == "reference"
                    else (
                        "/ kernel: wall "
                        + spread([x["time"] / y["time"] for x, y in zip(runs[e], ref)])
                        + ", cpu "
                        + spread([x["cpu"] / y["cpu"] for x, y in zip(runs[e], ref)])
                    )
                )
                last = runs[e][-1]
                detail = (
                    f"rebuilds {last['builds']}, fixed cost "
                    f"{1e3 * statistics.median(x['fixed'] for x in runs[e]):.0f} ms of CPU"
                    if e == "reference"
                    else f"% {format_breakdown(last['sections'])}, builds {last['builds']}"
                )
                print(
                    f"  {e:9s} {steps / cpu:8.0f} steps/s {grains * steps / cpu:9.3g} grain-steps/s"
                    f" (cpu)  {ratio:58s} {detail}"
                )
    plot(rows, a.plot)
    print(f"\ncost per grain-step against N: {a.plot}")


if __name__ == "__main__":
    main()
