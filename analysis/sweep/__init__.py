# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The sweep: a resumable grid of scene runs (python3 -m analysis sweep; docs/cluster.md).

Floors, each importing only those below it: grid (values and up-front checks) and store (the
sweep directory: atomic files, markers, records, the results table, the lock); core (Point,
Sweep, the plan of a run); the backends local (engine processes on this machine), partitions
(one LAMMPS multi-partition job) and slurm (array jobs, and the array task, which runs on the
local runner); cli, the command line on top. Job scripts are files in templates/."""
