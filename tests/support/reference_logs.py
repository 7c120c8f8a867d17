# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The reference logs (tests/golden/logs/, docs/deck.md): one small known-good run per shipped
deck on the launcher, its log.lammps committed, the thermo columns compared and their tolerance,
and the command that writes the logs again:

    SAWTOOTH_BUILD=build /usr/bin/python3 -m tests.support.reference_logs

Every run is four base cycles or less of the golden scene (tests/golden/README.md): short enough
that round-off stays far below the tolerance."""

import math
import shutil
import sys
import tempfile
from pathlib import Path

from analysis import engines, lammps_files
from tests.support import golden_run

LOGS = engines.REPO / "tests" / "golden" / "logs"
INPUTS = engines.INPUTS

# the golden scene, one progress line per cycle
SCENE = dict(golden_run.SCENE, thermo_cycles=1)
# the stability suite's energy run on the same scene: no dissipation, the base at rest (one cycle
# of one block: the deck checks the scene's protocol too)
ENERGY = dict(
    golden_run.SCENE,
    run_steps=80,
    sample_every=8,
    A=0,
    gamma_n=0,
    gamma_s=0,
    mu=0,
    cycles=1,
    blocks=1,
)
# the stability suite's isolated contact: two grains meeting head-on, a base disk held fixed
BODIES = dict(run_steps=400, dt=0.005)
BODY_ATOMS = [
    dict(id=1, type=1, d=1.0, x=4.0, y=5.0, vx=1.0),
    dict(id=2, type=1, d=0.9, x=6.0, y=5.0, vx=-1.0),
    dict(id=3, type=2, d=0.33, x=5.0, y=2.0),
]

# deck (relative to inputs/) -> the variables of its reference run
RUNS = {
    "in.sawtooth": SCENE,
    "in.partitions": SCENE,
    "stability/energy.lmp": ENERGY,
    "stability/bodies.lmp": BODIES,
}
# columns that hold the machine's timing, not the run's numbers
TIMING = {"CPU", "CPULeft"}
# |got - reference| <= TOLERANCE max(1, |reference|): the log prints 8 significant digits by
# default, and the golden scene's round-off stays below 1e-9 (tests/golden/README.md)
TOLERANCE = 1e-6


def log_name(deck: str) -> str:
    return deck.replace("/", "_") + ".log"


def _bodies_data(path: Path):
    lammps_files.write_sphere_data(path, (0.0, 10.0, 0.0, 10.0), BODY_ATOMS)


def _partition_tasks(tasks: Path, point: Path, variables: dict):
    """The task files of analysis/sweep/partitions.py for one point (inputs/in.partitions)."""
    tasks.mkdir(parents=True)
    point.mkdir(parents=True)
    lines = [f"variable {k} index {v}" for k, v in variables.items()]
    (point / "point.lmp").write_text("\n".join(lines + [f"variable out index {point}"]) + "\n")
    (tasks / "task1.lmp").write_text(
        f"variable pointdir string {point}\ninclude {point}/point.lmp\n"
    )
    (tasks / "reset.lmp").write_text("")


def run(deck: str, cwd: Path) -> Path:
    """Runs the reference run of a deck in cwd on the launcher; returns the log with its thermo."""
    (cwd / "out").mkdir(parents=True)  # the stability decks write into an existing out
    variables = dict(RUNS[deck], inputs=INPUTS, out=cwd / "out")
    launcher = engines.get("launcher")
    args = ()
    if deck == "stability/bodies.lmp":
        _bodies_data(cwd / "bodies.data")
        variables["data"] = cwd / "bodies.data"
    if deck == "in.partitions":
        point = cwd / "point"
        _partition_tasks(cwd / "tasks", point, RUNS[deck])
        variables = dict(tasks=cwd / "tasks", ntasks=1, inputs=INPUTS)
        args = ("-partition", "1x1", "-plog", "none", "-pscreen", "none")
    res = launcher.run_deck(INPUTS / deck, cwd, variables=variables, args=args)
    res.check()
    return cwd / "point" / "log.lammps" if deck == "in.partitions" else cwd / "log.lammps"


def thermo(log: Path) -> dict:
    """The thermo columns of a log's run that are compared (timing columns dropped)."""
    table = lammps_files.read_thermo(log)
    return {k: list(v) for k, v in table.items() if k not in TIMING}


def differences(got: dict, reference: dict, tolerance=TOLERANCE) -> list:
    """(column, row, got, reference) wherever the thermo tables differ beyond the tolerance."""
    if list(got) != list(reference):
        return [("columns", None, list(got), list(reference))]
    out = []
    for column, values in reference.items():
        if len(got[column]) != len(values):
            out.append((column, "rows", len(got[column]), len(values)))
            continue
        for row, (a, b) in enumerate(zip(got[column], values)):
            if not (math.isfinite(a) and abs(a - b) <= tolerance * max(1.0, abs(b))):
                out.append((column, row, a, b))
    return out


def main() -> int:
    LOGS.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for deck in RUNS:
            log = run(deck, Path(tmp) / log_name(deck))
            shutil.copy(log, LOGS / log_name(deck))
            print(f"wrote {LOGS / log_name(deck)} ({len(thermo(log)['Step'])} thermo rows)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
