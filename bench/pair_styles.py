#!/usr/bin/python3
"""Benchmark: gran/lj against stock LAMMPS styles of the same physics class on one packed 2D
configuration (~1300 grains of diameter 0.9-1.0 settled under gravity on a row of 0.33 disks).
All styles run the same steps in the lmp_sawtooth launcher, interleaved over several rounds;
the best round of each is reported, as steps/s, pair time per atom-step, and ratios."""

import argparse
import re
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines  # noqa: E402

# the same integration for settling and for every measured style
DYNAMICS = """neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
fix nve grains nve/sphere disc
fix g grains gravity 5 vector 0 -1 0
fix e2 all enforce2d
fix wall grains wall/reflect yhi EDGE
timestep 0.005
"""

PREPARE = """dimension 2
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
""" + DYNAMICS + """run 6000
write_data packed.data nocoeff
"""

STYLES = {
    "gran/lj": "pair_style gran/lj\npair_coeff * * 1 5 5 0.5\n",
    "hybrid/overlay lj/cut + gran/hooke": (
        "pair_style hybrid/overlay lj/cut 1.0664 gran/hooke 2000 NULL 50 NULL 0.5 1\n"
        "pair_coeff 1 1 lj/cut 1 0.95\npair_coeff 1 2 lj/cut 1 0.6575\n"
        "pair_coeff 2 2 lj/cut 1 0.33\npair_coeff * * gran/hooke\n"),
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


def timing(log: str):
    loop = float(re.search(r"Loop time of ([0-9.eE+-]+) on", log).group(1))
    pair = float(re.search(r"^Pair\s*\|\s*([0-9.eE+-]+)", log, re.M).group(1))
    atoms = int(re.search(r"for \d+ steps with (\d+) atoms", log).group(1))
    return loop, pair, atoms


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        engines.run_lammps(PREPARE, tmp / "prepare").check()
        data = tmp / "prepare" / "packed.data"
        best = {}
        for r in range(a.rounds):
            for name, style in STYLES.items():
                deck = RUN.format(data=data, style=style, dynamics=DYNAMICS, steps=a.steps)
                res = engines.run_lammps(deck,
                                         tmp / f"r{r}-{len(best)}").check()
                loop, pair, atoms = timing(res.stdout)
                if name not in best or loop < best[name][0]:
                    best[name] = (loop, pair, atoms)
    grains = atoms
    ref = best["gran/lj"]
    print(f"{grains} atoms (grains + base disks), {a.steps} steps, best of {a.rounds} rounds, 1 rank")
    print(f"{'style':38s} {'steps/s':>9s} {'pair us/atom-step':>18s} {'gran/lj speed-up':>17s}")
    for name, (loop, pair, n) in best.items():
        print(f"{name:38s} {a.steps / loop:9.1f} {1e6 * pair / (n * a.steps):18.4f} "
              f"{loop / ref[0]:16.2f}x")


if __name__ == "__main__":
    main()
