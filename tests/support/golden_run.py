# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The golden run (tests/golden/README.md): a four-cycle scene small enough that every engine
reproduces it to round-off, the numbers of its summary that are compared, the comparison with
its tolerance, and the command that writes the golden files again:

    SAWTOOTH_BUILD=build /usr/bin/python3 -m tests.support.golden_run
"""

import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

from analysis import engines
from analysis.results import Summary

GOLDEN_DIR = engines.REPO / "tests" / "golden"
GOLDEN = GOLDEN_DIR / "scene.json"
INITIAL_STATE = GOLDEN_DIR / "scene_initial.data"
KERNEL_GOLDEN = GOLDEN_DIR / "kernel_scene.json"  # the kernel's own grid (its random numbers)

# 40 grains, 176 base disks, 1600 steps: short enough that the engines agree to round-off
SCENE = dict(f=0.5, s=4, h=2, width=20, seed=7, cycles=4, equilibrate=0, blocks=2)

# |got - golden| <= TOLERANCE max(1, |golden|). Measured (tests/golden/README.md): round-off
# (other summation orders: skins 0.3-0.6, the kernel against LAMMPS) moves these numbers by at
# most 9e-10, a relative change of 1e-6 in gamma_n or mu by 3e-3 to 1e-2.
TOLERANCE = 1e-8

# the state of the scene at step 0 as the deck builds it, for the kernel, whose own grid uses
# another random sequence
MAKE_INITIAL_STATE = (
    engines.DECK_HEAD
    + """include ${inputs}/scene.lmp
include ${inputs}/dynamics.lmp
run 0
write_data state.data nocoeff
"""
)


def numbers(summary: Summary) -> dict:
    """What a golden run compares: how it ended, its size, and every measured number."""
    d = summary.data
    return {
        "finished": d["finished"],
        "grains": d["grains"],
        "steps_per_cycle": d["steps_per_cycle"],
        "dt_used": d["dt_used"],
        "blocks_done": d["blocks_done"],
        "levels_used": d["levels_used"],
        "overall": {k: d["overall"][k] for k in ("v", "err", "block_values")},
        "levels": [
            {k: l[k] for k in ("level", "z", "count", "density", "v", "err", "blocks_used")}
            for l in d["levels"]
        ],
    }


def differences(got, golden, tolerance=TOLERANCE, where="") -> list:
    """Every place where got and golden differ: numbers by more than the tolerance, anything
    else at all. Returns (where, got, golden) triples."""
    if isinstance(golden, dict):
        if set(got) != set(golden):
            return [(where, sorted(got), sorted(golden))]
        return [
            d for k in golden for d in differences(got[k], golden[k], tolerance, f"{where}/{k}")
        ]
    if isinstance(golden, list):
        if len(got) != len(golden):
            return [(where + " (length)", len(got), len(golden))]
        return [
            d
            for k, (a, b) in enumerate(zip(got, golden))
            for d in differences(a, b, tolerance, f"{where}[{k}]")
        ]
    if is_number(golden) and is_number(got):  # integers below 1e8 must then be equal
        ok = math.isfinite(got) and abs(got - golden) <= tolerance * max(1.0, abs(golden))
        return [] if ok else [(where, got, golden)]
    return [] if got == golden else [(where, got, golden)]


def is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def run(engine: str, out, scene=None, own_grid=False) -> Summary:
    """The golden scene on an engine: the deck on LAMMPS engines, the kernel from the deck's
    initial state (own_grid: from the grid it builds itself). scene overrides SCENE (the tests
    perturb it)."""
    out = Path(out)
    scene = scene or SCENE
    eng = engines.get(engine)
    extra = {} if eng.is_lammps or own_grid else {"from_data": INITIAL_STATE}
    return eng.run_scene(scene, out, extra=extra).check().summary()


def write_golden():
    """Writes the initial state and the summary of the launcher's run, once the kernel has
    reproduced it, and the summary of the kernel's run from its own grid."""
    with tempfile.TemporaryDirectory() as tmp:
        engines.run_lammps(MAKE_INITIAL_STATE, Path(tmp) / "state", variables=SCENE).check()
        state = (Path(tmp) / "state" / "state.data").read_text()
        launcher = run("launcher", Path(tmp) / "launcher")
        INITIAL_STATE.write_text(state)
        kernel = run("reference", Path(tmp) / "reference")
        kernel_grid = run("reference", Path(tmp) / "kernel_grid", own_grid=True)
    diff = differences(numbers(kernel), numbers(launcher))
    if diff:
        sys.exit(f"the kernel does not reproduce the launcher's run: {diff[:5]}")
    commit = subprocess.run(
        ["git", "-C", str(engines.REPO), "rev-parse", "--short", "HEAD"],
        capture_output=True,
        text=True,
    ).stdout.strip()
    for path, engine, summary in (
        (GOLDEN, "launcher", launcher),
        (KERNEL_GOLDEN, "reference", kernel_grid),
    ):
        made = {
            "engine": engine,
            "commit": commit,
            "lammps_version": engines.get(engine).provenance()["lammps_version"],
        }
        path.write_text(
            json.dumps({"scene": SCENE, "made_with": made, "numbers": numbers(summary)}, indent=1)
            + "\n"
        )
    print(f"wrote {GOLDEN}, {KERNEL_GOLDEN} and {INITIAL_STATE}")


if __name__ == "__main__":
    write_golden()
