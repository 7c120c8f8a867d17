# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Deck fragments shared by the plugin and engine tests: the styles loaded, a 2D granular header,
a full-precision force dump, and what gran/lj logs about its neighbour list."""

from analysis import engines

# the styles in either mode, as every deck loads them (inputs/styles.lmp)
LOAD_STYLES = f"include {engines.INPUTS}/styles.lmp\n"


def header(boundary="p p p", newton="${newton}"):
    """The start of a 2D granular test deck (the styles loaded in either mode)."""
    return LOAD_STYLES + (
        "dimension 2\nunits lj\natom_style sphere\n"
        f"boundary {boundary}\ncomm_modify vel yes\nnewton {newton}\n"
    )


HEADER_2D = header()

FORCE_DUMP = (
    "write_dump all custom forces.dump id x y vx vy omegaz fx fy tqz "
    "modify format float %.17g sort id\n"
)

# what gran/lj logs at init about the neighbour list it uses
OWN_LIST = "Pair gran/lj neighbour list: its own"
LAMMPS_LIST = "Pair gran/lj neighbour list: LAMMPS's"
