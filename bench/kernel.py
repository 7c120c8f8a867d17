#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Benchmark of the reference kernel alone at steady state, and of one kernel build against
another (--baseline: e.g. a build of main) side by side. For each layer thickness h (s = 20,
f = 0.5, width 90) the kernel settles the scene for --settle cycles and saves it; then every
build runs --cycles measured cycles from that same state, interleaved over --rounds rounds (the
order reversed every other round). Printed per build: grain-steps/s from the process's CPU time
(steadier than wall time on a shared machine), the ratio to the baseline in CPU and wall time
(median [min, max] over rounds: the noise; and the ratio of each build's fastest run, the
least disturbed), the list rebuild counts, and the largest difference between both builds'
forces at the settled state (relative to the largest force there): round-off when both evaluate
the same forces, whatever order they sum them in (their trajectories then part at round-off
level and are compared by their statistics, not byte for byte)."""

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines, results  # noqa: E402
from bench.timing import spread  # noqa: E402

SCENE = dict(s=20, f=0.5, width=90)


def run(binary, params, out):
    """One kernel run: (CPU time of the whole process, wall time of its stepping, summary, stdout)."""
    out.mkdir(parents=True, exist_ok=True)
    cmd = [str(binary)] + [f"--{k}={v}" for k, v in params.items()] + [f"--out={out}"]
    with open(out / "stdout", "w+") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        _, status, usage = os.wait4(proc.pid, 0)
        log.seek(0)
        text = log.read()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{text[-2000:]}")
    summary = results.Summary.load(out)
    return usage.ru_utime + usage.ru_stime, summary.data["wall_time"], summary, text


def forces_at(binary, state, out, extra):
    """Forces and torques at the state in the data file, by grain id (the builds' force dumps)."""
    out.mkdir(parents=True, exist_ok=True)
    dump = out / "forces.txt"
    cmd = [str(binary), f"--from_data={state}", "--steps=0", f"--dump_forces={dump}"]
    cmd += [f"--{k}={v}" for k, v in dict(SCENE, **extra).items()] + [f"--out={out}"]
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{done.stdout[-2000:]}")
    rows = (line.split() for line in dump.read_text().splitlines() if not line.startswith("#"))
    return {int(r[0]): tuple(float(c) for c in r[1:4]) for r in rows}


def force_difference(a, b):
    """Largest |f_a - f_b| (fx, fy, tz) over all atoms, relative to the largest |f_a|."""
    if a.keys() != b.keys():
        sys.exit("the force dumps list different atoms")
    worst = max(max(abs(x - y) for x, y in zip(a[k], b[k])) for k in a)
    scale = max(max(abs(x) for x in f) for f in a.values())
    return worst / scale


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--h", type=int, nargs="+", default=[4, 10, 16, 32])
    ap.add_argument("--settle", type=int, default=100, help="cycles to reach steady state")
    ap.add_argument("--cycles", type=int, default=20, help="measured cycles (at least 20)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--binary", default=None, help="sawtooth-ref to measure (default: the build's)")
    ap.add_argument("--baseline", default=None, help="another sawtooth-ref to compare with")
    ap.add_argument("--strata", choices=("yes", "no"), default="yes")
    ap.add_argument(
        "--skin", type=float, default=None, help="neighbour skin (default: the kernel's)"
    )
    a = ap.parse_args()
    if a.cycles < 20:
        ap.error(f"--cycles {a.cycles}: a steady-state rate needs at least 20 measured cycles")
    builds = {"kernel": Path(a.binary or engines.paths()["reference"]).resolve()}
    if a.baseline:
        builds["baseline"] = Path(a.baseline).resolve()
    for name, path in builds.items():
        if not os.access(path, os.X_OK):
            ap.error(f"{name} {path}: not an executable")
    order = list(builds)
    extra = {} if a.skin is None else {"skin": a.skin}
    print(
        f"s = 20, f = 0.5, width 90, strata {a.strata}; settled {a.settle} cycles, then "
        f"{a.cycles} cycles measured; {a.rounds} interleaved rounds, one core each"
    )
    for name, path in builds.items():
        print(f"  {name}: {path}")
    with tempfile.TemporaryDirectory() as tmp:
        for h in a.h:
            base = Path(tmp) / f"h{h}"
            state = base / "settled.data"
            run(
                builds["kernel"],
                dict(
                    SCENE,
                    h=h,
                    cycles=a.settle,
                    equilibrate=0,
                    blocks=1,
                    strata="no",
                    write_data=state,
                    **extra,
                ),
                base / "settle",
            )
            runs = {name: [] for name in order}
            for r in range(a.rounds):
                for name in order if r % 2 == 0 else order[::-1]:
                    out = base / f"{name}-{r}"
                    runs[name].append(
                        run(
                            builds[name],
                            dict(
                                SCENE,
                                cycles=a.cycles,
                                equilibrate=0,
                                blocks=1,
                                strata=a.strata,
                                from_data=state,
                                **extra,
                            ),
                            out,
                        )
                    )
            print(f"\nh = {h}")
            for name in order:
                cpu = statistics.median(x[0] for x in runs[name])
                summary, text = runs[name][-1][2], runs[name][-1][3]
                work = summary.grain_steps
                rebuilt = re.search(r"rebuilt (\d+) \(grain-grain\) and (\d+) \(grain-base\)", text)
                line = (
                    f"  {name:8s} {summary.grains:5d} grains {work / cpu:9.3g} grain-steps/s "
                    f"(cpu), rebuilds {rebuilt.group(1)} grain-grain {rebuilt.group(2)} "
                    f"grain-base"
                )
                if name != "kernel":
                    ref = runs["kernel"]
                    best = min(x[0] for x in runs[name]) / min(y[0] for y in ref)
                    line += (
                        "\n           kernel speed-up: cpu "
                        + spread([x[0] / y[0] for x, y in zip(runs[name], ref)])
                        + f" (fastest runs {best:.2f}), wall "
                        + spread([x[1] / y[1] for x, y in zip(runs[name], ref)])
                    )
                    diff = force_difference(
                        forces_at(builds["kernel"], state, base / "forces-kernel", extra),
                        forces_at(builds[name], state, base / f"forces-{name}", extra),
                    )
                    line += f"; forces at the settled state differ by {diff:.1e} (relative)"
                print(line, flush=True)


if __name__ == "__main__":
    start = time.time()
    main()
    print(f"\n({time.time() - start:.0f} s in all)")
