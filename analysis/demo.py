# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis demo: one scene, its flow table, profile plot and snapshot."""

import sys
from pathlib import Path

from analysis import plots
from analysis.scene import Summary, run_scene


def add_parser(sub):
    d = sub.add_parser("demo", help="run one scene and show its flow profile")
    d.add_argument("--f", type=float, default=0.5)
    d.add_argument("--s", type=int, default=10)
    d.add_argument("--h", type=int, default=4)
    d.add_argument("--cycles", type=int, default=1000)
    d.add_argument("--equilibrate", type=int, default=100)
    d.add_argument("--blocks", type=int, default=10)
    d.add_argument("--engine", choices=["launcher", "plugin", "reference"], default="launcher")
    d.add_argument("--np", type=int, default=1)
    d.add_argument("--out", default="runs/demo")
    d.set_defaults(run=run)


def run(args):
    params = dict(f=args.f, s=args.s, h=args.h, cycles=args.cycles,
                  equilibrate=args.equilibrate, blocks=args.blocks, image="yes")
    out = Path(args.out)
    print(f"running the sawtooth scene {params} with the {args.engine} engine into {out} ...",
          flush=True)
    res = run_scene(params, out, engine=args.engine, np=args.np)
    if res.returncode != 0:
        print("\n".join(res.output.splitlines()[-20:]), file=sys.stderr)
        return 1
    summary = Summary.load(out / "summary.json")
    print(f"done in {res.wall_time:.0f} s\n")
    print(summary.table())
    plots.profile_plot([(f"s={args.s} f={args.f} h={args.h}", summary)], out / "profile.png",
                       title="stratified flow v(z)")
    plots.snapshot_plot(out / "snapshot.dump", summary, out / "snapshot.png")
    print(f"\nwrote {out / 'profile.png'} and {out / 'snapshot.png'}")
    return 0
