# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""What the benchmarks read from a LAMMPS log: the loop time, its section breakdown and the
number of neighbour-list builds (of the last run in the log), and the spread of repeated ratios."""

import re
import statistics

SECTIONS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")


def loop_time(log: str) -> float:
    """Wall time of the last run's loop, in s."""
    return float(re.findall(r"Loop time of ([0-9.eE+-]+) on", log)[-1])


def breakdown(log: str) -> dict:
    """Per-section share of the last run's loop time, in % (LAMMPS's own timer)."""
    table = log[log.rindex("MPI task timing breakdown") :]
    shares = {}
    for name in SECTIONS:
        m = re.search(rf"^{name}\s*\|.*\|\s*([0-9.]+)\s*$", table, re.M)
        if m:
            shares[name] = float(m.group(1))
    return shares


def cpu_share(log: str) -> float:
    """Fraction of the last loop's wall time the process had a core (LAMMPS's 'CPU use'): on a
    shared machine loop time x this share is the time the run itself cost."""
    return float(re.findall(r"([0-9.]+)% CPU use", log)[-1]) / 100.0


def neighbor_builds(log: str) -> int:
    return int(re.findall(r"Neighbor list builds = (\d+)", log)[-1])


def format_breakdown(shares: dict) -> str:
    return " ".join(f"{k} {v:4.1f}" for k, v in shares.items() if k != "Output")


def spread(values) -> str:
    """median [min, max] of repeated measurements: the noise of a shared machine, shown."""
    return f"{statistics.median(values):.2f} [{min(values):.2f}, {max(values):.2f}]"
