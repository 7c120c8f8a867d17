#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The cost of the flow field on both engines, side by side: the same point without the field,
with it sampled every 10 steps (the default), every step, and every 10 steps with the levels'
momentum balance (field_forces yes), in interleaved rounds; the CPU time (user + system) of
each run, which a shared machine disturbs less than the wall time. Prints one line per engine
and setting: the median CPU time and the overhead against no field."""

import argparse
import resource
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines, parameters  # noqa: E402

GRID = dict(field_nx=20, field_nphase=8)  # the height bins are the levels (dz, nlevels)


SETTINGS = ("off", 10, 1, "forces")
LABELS = {
    "off": "no field",
    10: "field every 10",
    1: "field every 1",
    "forces": "every 10 + forces",
}


def field_params(setting, nz) -> dict:
    """The deck variables (the kernel's options alike) of a run without the field ('off'), with
    it sampled every `setting` steps, or every 10 with the balance ('forces')."""
    if setting == "off":
        return {}
    if setting == "forces":
        return dict(GRID, field="yes", field_nz=nz, field_every=10, field_forces="yes")
    return dict(GRID, field="yes", field_nz=nz, field_every=setting)


def cpu_seconds(run):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    run()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--s", type=int, default=40)
    ap.add_argument("--h", type=int, default=8)
    ap.add_argument("--cycles", type=int, default=60)
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    point = dict(s=a.s, h=a.h, cycles=a.cycles, equilibrate=10, blocks=10)
    nz = int(-(-(2.0 + 3 * a.h + 10) // 1.2))  # the deck's nlevels (auto)
    chosen = {"lammps": engines.get("launcher"), "reference": engines.get("reference")}
    times = {}
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        for r in range(a.rounds):
            for setting in SETTINGS:
                for name, engine in chosen.items():
                    out = work / f"{name}_{setting}_{r}"
                    params = {
                        **point,
                        **field_params(setting, nz),
                        **parameters.no_restarts(engine),
                    }
                    times.setdefault((name, setting), []).append(
                        cpu_seconds(lambda: engine.run_scene(params, out, screen=False).check())
                    )
    print(f"s = {a.s}, h = {a.h}, {a.cycles} cycles (10 discarded), {a.rounds} rounds")
    for engine in ("lammps", "reference"):
        base = statistics.median(times[(engine, "off")])
        for setting in SETTINGS:
            t = statistics.median(times[(engine, setting)])
            print(
                f"{engine:9s} {LABELS[setting]:17s} {t:7.2f} s CPU  "
                f"overhead {100 * (t / base - 1):+6.1f} %"
            )


if __name__ == "__main__":
    main()
