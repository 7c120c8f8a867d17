#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Benchmark of the full vibrated-sawtooth scene (s = 20, f = 0.5; h = 4 and h = 10) in launcher
mode: gran/lj + fix flow/strata against the same scene on stock styles (hybrid/overlay lj/cut +
gran/hooke for the contacts, compute chunk/atom + fix ave/chunk for the strata), and the cost of
the strata fix itself (the same gran/lj scene with and without it). All variants run the same
steps in one program run from the initial grid, interleaved over rounds; the CPU time of each
(loop time x LAMMPS's CPU share: steadier on a shared machine), median over rounds, is reported."""

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import cost, engines, parameters  # noqa: E402
from bench.timing import cpu_share, loop_time  # noqa: E402

HEAD = engines.DECK_HEAD + "include ${inputs}/scene.lmp\n"
DEFAULTS = parameters.defaults()  # s = 20, f = 0.5, the deck's scene

# stock contact styles of the same class: LJ with type-averaged sigma plus Hookean friction
# (after the deck's dynamics, which gives gran/lj's base pair cutoff 0 and the grain-base
# contacts to fix base/contact, its lists to the grains: stock's pair style takes every
# contact, 'none' between base disks)
STOCK_PAIR = """unfix base_contact
neigh_modify include all
pair_style hybrid/overlay lj/cut 1.0664 gran/hooke 2000 NULL 50 NULL 0.5 1
pair_coeff * * gran/hooke
pair_coeff 1 1 lj/cut 1 0.95
pair_coeff 1 2 lj/cut 1 0.6400
pair_coeff 2 2 none
"""

FLOW_FIX = (
    "fix strata grains flow/strata ${steps_per_cycle} 0.0 ${dz} ${nlevels} origin 0 "
    "equilibrate 0 cycles ${cycles} blocks 1 file strata.dat summary summary.json\n"
)
STOCK_STRATA = (
    "compute lay grains chunk/atom bin/1d y 0.0 ${dz} units box ids nfreq discard yes\n"
    "fix prof grains ave/chunk 1 ${steps_per_cycle} ${steps_per_cycle} lay vx "
    "ave one file prof.dat\n"
)
TAIL = "thermo ${nsteps}\nrun ${nsteps}\n"

VARIANTS = {
    "gran/lj + flow/strata": HEAD + "include ${inputs}/dynamics.lmp\n" + FLOW_FIX + TAIL,
    "gran/lj, no strata fix": HEAD + "include ${inputs}/dynamics.lmp\n" + TAIL,
    "stock: hybrid/overlay + chunk/atom": HEAD
    + "include ${inputs}/dynamics.lmp\n"
    + STOCK_PAIR
    + STOCK_STRATA
    + TAIL,
}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cycles", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--h", type=int, nargs="+", default=[4, 10])
    a = ap.parse_args()
    launcher = engines.get("launcher")
    with tempfile.TemporaryDirectory() as tmp:
        for h in a.h:
            times = {name: [] for name in VARIANTS}
            for r in range(a.rounds):
                for k, (name, deck) in enumerate(VARIANTS.items()):
                    res = launcher.run_deck(
                        deck,
                        Path(tmp) / f"h{h}-r{r}-{k}",
                        variables=dict(h=h, cycles=a.cycles, equilibrate=0, blocks=1),
                    ).check()
                    times[name].append(loop_time(res.stdout) * cpu_share(res.stdout))
            median = {name: statistics.median(t) for name, t in times.items()}
            values = {**DEFAULTS, "h": h, "cycles": a.cycles}
            steps = cost.steps(values)
            ref = median["gran/lj + flow/strata"]
            print(
                f"h = {h}, s = {DEFAULTS['s']}, f = {DEFAULTS['f']}: {cost.grains(values)} "
                f"grains, {steps} steps, median CPU time of {a.rounds} rounds"
            )
            for name, t in median.items():
                print(
                    f"  {name:38s} {steps / t:9.0f} steps/s   time ratio to gran/lj + strata "
                    f"{t / ref:5.2f}"
                )
            strata_cost = (ref - median["gran/lj, no strata fix"]) / ref
            print(f"  strata fix cost: {100 * strata_cost:+.1f} % of a step")


if __name__ == "__main__":
    main()
