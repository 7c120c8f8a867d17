#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Benchmark: the kernel's and LAMMPS's steps as multiples of the floor of the work the physics
needs on this processor. For each layer thickness h (s = 20, f = 0.5, width 90) the kernel
settles the scene for --settle cycles and writes the state (a LAMMPS data file, at a base
minimum), then the states at --phases phases of one more cycle. sawtooth-ref-floor (built with
the kernel) times, on each phase's contact set (every pair closer than 2^(1/6) sigma_ij), the
contact law over contiguous arrays and one velocity-Verlet update of each grain, with the
fastest code for that work; their sum, averaged over the phases, is the floor of a step. Then
the kernel (and --baseline, another kernel build) and LAMMPS (the launcher, and the plugin host
where built) run --cycles measured cycles from the settled state, the deck's measurement on,
one core each, interleaved over --rounds rounds (the order reversed every other round).
Printed per h: the floor's parts, and for each engine its CPU time per step and that time as a
multiple of the floor (median [min, max] over rounds), and the kernel's speed-up over the
baseline round by round."""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import cost, engines, parameters  # noqa: E402
from bench.kernel import run as run_kernel  # noqa: E402
from bench.timing import cpu_share, loop_time, spread  # noqa: E402

DEFAULTS = parameters.defaults()
SCENE = {k: DEFAULTS[k] for k in ("s", "f", "width")}

# the deck's dynamics and measurement from a data file the kernel wrote (base at its lowest point)
FROM_DATA = (
    engines.DECK_HEAD
    + """read_data ${data}
group grains type 1
group base type 2
pair_style gran/lj arms ${arms} overlap_limit ${overlap_limit} step_limit ${step_limit}
pair_coeff * * ${eps} ${gamma_n} ${gamma_s} ${mu}
timestep ${dt_used}
include ${inputs}/dynamics.lmp
include ${inputs}/measure.lmp
thermo ${nsteps}
run ${nsteps}
"""
)


def floor_program(args) -> Path:
    """sawtooth-ref-floor: --floor, or beside the build's sawtooth-ref."""
    path = Path(args.floor or Path(engines.paths()["reference"]).parent / "sawtooth-ref-floor")
    if not path.is_file():
        sys.exit(f"{path}: not built (cmake --build build --target sawtooth-ref-floor)")
    return path


def floor(program, states, rounds):
    """The floor's parts, s per step, averaged over the states (sawtooth-ref-floor --json)."""
    done = subprocess.run(
        [str(program), *map(str, states), "--rounds", str(rounds), "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        sys.exit(f"{program} failed:\n{done.stderr[-2000:]}")
    return json.loads(done.stdout)


def advance(binary, settled, steps, state, params):
    """The settled state `steps` steps on (no measurement), written to state."""
    cmd = [str(binary), f"--from_data={settled}", f"--steps={steps}", f"--write_data={state}"]
    cmd += [f"--{k}={v}" for k, v in params.items()] + [f"--out={state.parent}"]
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{done.stdout[-2000:]}{done.stderr[-2000:]}")


def lammps(engine, h, cycles, data, cwd):
    """CPU time of LAMMPS's loop (loop time x its CPU share) from the data file."""
    res = engine.run_deck(
        FROM_DATA,
        cwd,
        variables=dict(SCENE, h=h, cycles=cycles, equilibrate=0, blocks=1, data=data, out=cwd),
    ).check()
    return loop_time(res.stdout) * cpu_share(res.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--h", type=int, nargs="+", default=[4, 10, 16])
    ap.add_argument("--settle", type=int, default=300, help="cycles to reach steady state")
    ap.add_argument("--phases", type=int, default=8, help="states through one cycle for the floor")
    ap.add_argument("--cycles", type=int, default=20, help="measured cycles (at least 20)")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--floor-rounds", type=int, default=30, help="rounds of each floor timing")
    ap.add_argument("--binary", default=None, help="sawtooth-ref to measure (default: the build's)")
    ap.add_argument("--baseline", default=None, help="another sawtooth-ref to measure beside it")
    ap.add_argument("--floor", default=None, help="sawtooth-ref-floor (default: the build's)")
    ap.add_argument("--no-lammps", action="store_true", help="leave LAMMPS out")
    a = ap.parse_args()
    if a.cycles < 20:
        ap.error(f"--cycles {a.cycles}: a steady-state rate needs at least 20 measured cycles")
    if not 1 <= a.phases <= 1000:
        ap.error(f"--phases {a.phases}: an integer in [1, 1000]")
    if not 1 <= a.rounds <= 1000 or not 1 <= a.floor_rounds <= 100000:
        ap.error("--rounds: an integer in [1, 1000]; --floor-rounds: in [1, 100000]")
    program = floor_program(a)
    kernels = {"kernel": Path(a.binary or engines.paths()["reference"]).resolve()}
    if a.baseline:
        kernels["baseline"] = Path(a.baseline).resolve()
    for name, path in kernels.items():
        if not path.is_file():
            ap.error(f"{name} {path}: not an executable")
    lammps_engines = [] if a.no_lammps else ["launcher"]
    if not a.no_lammps and not engines.get("plugin").missing():
        lammps_engines.append("plugin")
    order = list(kernels) + lammps_engines
    steps = cost.steps({**DEFAULTS, "cycles": a.cycles})
    per_cycle = steps // a.cycles
    print(
        f"s = {SCENE['s']}, f = {SCENE['f']}, width {SCENE['width']:g}; settled {a.settle} "
        f"cycles, the floor over {a.phases} phases of a cycle; then {a.cycles} cycles ({steps} "
        f"steps) measured, {a.rounds} interleaved rounds, one core each, CPU time"
    )
    for name, path in kernels.items():
        print(f"  {name}: {path}")
    print(f"  floor: {program}")
    with tempfile.TemporaryDirectory() as tmp:
        for h in a.h:
            base = Path(tmp) / f"h{h}"
            settled = base / "settled.data"
            params = dict(SCENE, h=h, equilibrate=0, blocks=1)
            run_kernel(
                kernels["kernel"],
                dict(params, cycles=a.settle, strata="no", write_data=settled),
                base / "settle",
            )
            states = [settled]
            for k in range(1, a.phases):
                states.append(base / f"phase{k}.data")
                advance(kernels["kernel"], settled, k * per_cycle // a.phases, states[-1], SCENE)
            fl = floor(program, states, a.floor_rounds)
            runs = {e: [] for e in order}
            for r in range(a.rounds):
                for e in order if r % 2 == 0 else order[::-1]:
                    cwd = base / f"{e}-{r}"
                    if e in kernels:
                        cpu = run_kernel(
                            kernels[e], dict(params, cycles=a.cycles, from_data=settled), cwd
                        )[0]
                    else:
                        cpu = lammps(engines.get(e), h, a.cycles, settled, cwd)
                    runs[e].append(cpu / steps)
            per_step = fl["floor"]
            print(
                f"\nh = {h}: {fl['grains']} grains, {fl['contacts']:.0f} contacts per state "
                f"(mean); floor {1e6 * per_step:.2f} us per step = law {1e6 * fl['law']:.2f} + "
                f"update {1e6 * fl['update']:.2f} ({fl['grains'] / per_step:.3g} grain-steps/s); "
                f"the law gathered and scattered by index {1e6 * fl['gathered']:.2f} us "
                f"({fl['gathered'] / per_step:.1f} floors)"
            )
            for e in order:
                times = runs[e]
                line = (
                    f"  {e:9s} {1e6 * statistics.median(times):8.2f} us per step "
                    f"{fl['grains'] / statistics.median(times):9.3g} grain-steps/s   "
                    f"x floor {spread([t / per_step for t in times])}"
                )
                if e == "baseline":
                    speedup = [b / k for b, k in zip(times, runs["kernel"])]
                    line += f"; kernel speed-up over it {spread(speedup)}"
                print(line)


if __name__ == "__main__":
    main()
