# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""sawtooth analysis harness: run the engines (LAMMPS launcher, LAMMPS plugin host, reference
kernel), read their outputs, and drive studies."""
