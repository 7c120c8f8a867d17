#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Benchmark: gran/lj against stock LAMMPS styles of the same physics class on one packed 2D
configuration (~1300 grains of diameter 0.9-1.0 settled under gravity on a row of 0.33 disks),
with the integration the scene uses (fix nve/disc with gravity). All styles run the same steps
in the lmp_sawtooth launcher (and gran/lj also in --baseline, another build of the launcher, e.g.
one of main), interleaved over rounds (order reversed every other round). Printed:
steps/s and pair time per atom-step from CPU time (loop time x LAMMPS's 'CPU use': the time the
run had a core on a shared machine), LAMMPS's section breakdown, and the whole-step time ratio
of each style to gran/lj, median [min, max] over rounds."""

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines  # noqa: E402
from bench.timing import breakdown, cpu_share, format_breakdown, loop_time, spread  # noqa: E402

# the same integration for settling and for every measured style
DYNAMICS = """neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
fix nve grains nve/disc gravity 5
fix wall grains wall/reflect yhi EDGE
timestep 0.005
"""

PREPARE = (
    """dimension 2
units lj
atom_style sphere
boundary p f p
comm_modify vel yes
region box block 0 60 -1 60 -0.5 0.5
create_box 2 box
lattice sq 36.730945821854 origin 0 0 0
region floor block INF INF -0.01 0.01 -0.01 0.01 units box
create_atoms 2 region floor
lattice sq 1.0 origin 0.5 0.5 0
region stack block 0 60 0.7 22.7 INF INF units box
create_atoms 1 region stack
group base type 2
group grains type 1
set type 2 diameter 0.33
variable d atom 0.9+0.1*random(0,1,4711)
set group grains diameter v_d
set type * density/disc 1.2732395447
velocity grains create 0.5 4711 loop geom
pair_style gran/lj
pair_coeff * * 1 5 5 0.5
"""
    + DYNAMICS
    + """run 6000
write_data packed.data nocoeff
"""
)

STYLES = {
    "gran/lj": "pair_style gran/lj\npair_coeff * * 1 5 5 0.5\n",
    "hybrid/overlay lj/cut + gran/hooke": (
        "pair_style hybrid/overlay lj/cut 1.0664 gran/hooke 2000 NULL 50 NULL 0.5 1\n"
        "pair_coeff 1 1 lj/cut 1 0.95\npair_coeff 1 2 lj/cut 1 0.6575\n"
        "pair_coeff 2 2 lj/cut 1 0.33\npair_coeff * * gran/hooke\n"
    ),
    "gran/hooke": "pair_style gran/hooke 2000 NULL 50 NULL 0.5 1\npair_coeff * *\n",
    "lj/cut": "pair_style lj/cut 1.0664\npair_coeff 1 1 1 0.95\npair_coeff 1 2 1 0.6575\n"
    "pair_coeff 2 2 1 0.33\n",
}

RUN = """dimension 2
units lj
atom_style sphere
boundary p f p
comm_modify vel yes
read_data {data}
group base type 2
group grains type 1
{style}{dynamics}thermo 1000
run {steps}
"""


def measure(log: str):
    cpu = loop_time(log) * cpu_share(log)
    return dict(cpu=cpu, pair=cpu * breakdown(log)["Pair"] / 100, sections=breakdown(log))


BASELINE = "gran/lj in --baseline"


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument(
        "--baseline",
        type=Path,
        help="another lmp_sawtooth (e.g. built from main): its gran/lj is timed beside this one's",
    )
    a = ap.parse_args()
    launcher = engines.get("launcher")
    cases = {name: (launcher, style) for name, style in STYLES.items()}
    if a.baseline:
        if not a.baseline.is_file():
            sys.exit(f"pair_styles.py: --baseline {a.baseline} is not a file")
        cases[BASELINE] = (engines.Launcher(a.baseline.resolve()), STYLES["gran/lj"])
    runs = {name: [] for name in cases}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        res = launcher.run_deck(PREPARE, tmp / "prepare").check()
        data = tmp / "prepare" / "packed.data"
        atoms = int(next(l.split()[0] for l in data.read_text().splitlines() if "atoms" in l))
        for r in range(a.rounds):
            for k, name in enumerate(cases if r % 2 == 0 else list(cases)[::-1]):
                engine, style = cases[name]
                deck = RUN.format(data=data, style=style, dynamics=DYNAMICS, steps=a.steps)
                res = engine.run_deck(deck, tmp / f"r{r}-{k}").check()
                runs[name].append(measure(res.stdout))
    ref = runs["gran/lj"]
    print(
        f"{atoms} atoms (grains + base disks), {a.steps} steps, {a.rounds} interleaved rounds, "
        f"1 rank; CPU time, medians"
    )
    print(
        f"{'style':36s} {'steps/s':>8s} {'pair us/atom-step':>18s}  {'time / gran/lj':24s} "
        f"section shares (last round, %)"
    )
    for name, rs in runs.items():
        cpu = statistics.median(x["cpu"] for x in rs)
        pair = statistics.median(x["pair"] for x in rs)
        ratio = spread([x["cpu"] / y["cpu"] for x, y in zip(rs, ref)])
        print(
            f"{name:36s} {a.steps / cpu:8.0f} {1e6 * pair / (atoms * a.steps):18.4f}  "
            f"{ratio:24s} {format_breakdown(rs[-1]['sections'])}"
        )
    if a.baseline:
        pair = spread([x["pair"] / y["pair"] for x, y in zip(runs[BASELINE], ref)])
        print(f"pair time of --baseline's gran/lj / this build's: {pair}")


if __name__ == "__main__":
    main()
