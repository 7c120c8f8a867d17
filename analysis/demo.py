# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis demo: one scene, its flow table, profile plot and snapshot."""

import sys

from analysis import engines, parameters, paths, plots

DEFAULTS = parameters.defaults()


def add_parser(sub):
    d = sub.add_parser("demo", help="run one scene and show its flow profile")
    d.add_argument("--f", type=float, default=DEFAULTS["f"])
    d.add_argument("--s", type=int, default=parameters.DEMO_TEETH)
    for name in ("h", "cycles", "equilibrate", "blocks"):
        d.add_argument(f"--{name}", type=int, default=DEFAULTS[name])
    d.add_argument("--engine", type=engines.argument, default="launcher")
    d.add_argument("--np", type=int, default=1)
    d.add_argument(
        "--out", default="runs/demo", type=paths.caller_path, help="output directory (runs/demo)"
    )
    d.set_defaults(run=run)


def run(args):
    params = dict(
        f=args.f,
        s=args.s,
        h=args.h,
        cycles=args.cycles,
        equilibrate=args.equilibrate,
        blocks=args.blocks,
        image="yes",
    )
    out = args.out
    engine = engines.get(args.engine)
    print(
        f"running the sawtooth scene {params} with the {engine.name} engine into {out} ...",
        flush=True,
    )
    res = engine.run_scene(params, out, ranks=args.np)
    if res.returncode != 0:
        print("\n".join(res.output.splitlines()[-20:]), file=sys.stderr)
        return 1
    summary = res.summary()
    print(f"done in {res.wall_time:.0f} s\n")
    print(summary.table())
    plots.profile_plot([summary], out / "profile.png", title=f"stratified flow v(z), h = {args.h}")
    plots.snapshot_plot(out / "snapshot.dump", summary, out / "snapshot.png")
    print(f"\nwrote {out / 'profile.png'} and {out / 'snapshot.png'}")
    return 0
