# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""sawtooth analysis harness: run the engines (LAMMPS launcher, LAMMPS plugin host, reference
kernel), read their outputs, and drive studies. Layers: paths (where the harness's files are),
engines (run an engine, how it ended), results (summary.json), parameters (the deck's variables);
the sweep package (analysis/sweep/: its core, its store and its backends); the commands
(python3 -m analysis) and the notebook API (`from analysis import api`, docs/python_api.md) sit
on them."""
