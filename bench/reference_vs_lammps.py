#!/usr/bin/python3
"""Benchmark: the reference kernel against LAMMPS (plugin host and launcher) on the same scene,
one core each, in one program run: steps/s, grain-steps/s and the kernel's speed-up, and how the
cost grows with the number of grains (h = 4, 8, 16, 32 at width 90; width 90, 180, 360 at h = 4,
teeth 4.5 wide). Each engine runs with its own default neighbor settings; the time is the
engine's own loop time (LAMMPS 'Loop time', the kernel's summary), best of --rounds."""

import argparse
import json
import re
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines  # noqa: E402
from analysis.scene import run_scene  # noqa: E402


def lammps_rate(params, cwd, mode):
    res = run_scene(params, cwd, engine=mode)
    res.check()
    loop = float(re.search(r"Loop time of ([0-9.eE+-]+) on", res.stdout).group(1))
    return loop


def reference_rate(params, cwd):
    engines.run_reference(params, cwd).check()
    data = json.loads((Path(cwd) / "summary.json").read_text())
    return data["wall_time"]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cycles", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=2)
    a = ap.parse_args()
    scenes = [(4, 90), (8, 90), (16, 90), (32, 90), (4, 180), (4, 360)]
    print(f"f = 0.5, teeth 4.5 wide, {a.cycles} cycles ({400 * a.cycles} steps), best of "
          f"{a.rounds}, one core")
    print(f"{'h':>3s} {'width':>5s} {'grains':>6s} | {'engine':9s} {'steps/s':>9s} "
          f"{'grain-steps/s':>14s} {'kernel speed-up':>16s}")
    with tempfile.TemporaryDirectory() as tmp:
        for h, width in scenes:
            params = dict(f=0.5, h=h, width=width, s=int(width / 4.5), cycles=a.cycles,
                          equilibrate=0, blocks=1)
            best = {}
            for r in range(a.rounds):
                for engine in ("reference", "plugin", "launcher"):
                    cwd = Path(tmp) / f"{h}-{width}-{engine}-{r}"
                    t = (reference_rate(params, cwd) if engine == "reference"
                         else lammps_rate(params, cwd, engine))
                    best[engine] = min(best.get(engine, t), t)
            steps = 400 * a.cycles
            grains = h * int(width)
            for engine, t in best.items():
                speedup = best["plugin"] / best["reference"] if engine == "reference" else None
                print(f"{h:3d} {width:5d} {grains:6d} | {engine:9s} {steps / t:9.0f} "
                      f"{grains * steps / t:14.3g} "
                      + (f"{speedup:15.2f}x" if speedup else ""))


if __name__ == "__main__":
    main()
