# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Deck fragments shared by the plugin and engine tests: the styles loaded, a granular header,
a lone grain crossing a box, a full-precision force dump, and what gran/lj logs about its
neighbour list."""

from analysis import engines

# the styles in either mode, as every deck loads them (inputs/styles.lmp)
LOAD_STYLES = f"include {engines.INPUTS}/styles.lmp\n"


def header(boundary="p p p", newton="${newton}", dimension=2):
    """The start of a granular test deck, 2D unless told (the styles loaded in either mode)."""
    return LOAD_STYLES + (
        f"dimension {dimension}\nunits lj\natom_style sphere\n"
        f"boundary {boundary}\ncomm_modify vel yes\nnewton {newton}\n"
    )


HEADER_2D = header()

# one grain of diameter 1 at (5, 5) in a 10 x 10 box, moving along x at 0.5: no contacts, so a
# fix's sums over it are known in advance
ONE_GRAIN = (
    "region box block 0 10 0 10 -0.5 0.5\ncreate_box 1 box\ncreate_atoms 1 single 5 5 0\n"
    "set type 1 diameter 1.0\npair_style gran/lj\npair_coeff * * 1.0 0.0 0.0 0.0\n"
    "velocity all set 0.5 0.0 0.0\n"
)


def one_grain_deck(fixes, steps=20, end='print "AFTER THE RUN"\n') -> str:
    """A deck of ONE_GRAIN on the settings of every sawtooth deck (inputs/setup.lmp), integrated
    (nve, enforce2d) in group grains: the lines fixes, a run of steps, then the lines end."""
    return (
        f"variable inputs index {engines.INPUTS}\ninclude ${{inputs}}/setup.lmp\n"
        + ONE_GRAIN
        + "fix nve all nve\nfix two all enforce2d\ngroup grains type 1\n"
        + fixes
        + f"run {steps}\n"
        + end
    )


HEADER_3D = header(dimension=3)
FORCE_DUMP = (
    "write_dump all custom forces.dump id x y vx vy omegaz fx fy tqz "
    "modify format float %.17g sort id\n"
)
FORCE_DUMP_3D = (
    "write_dump all custom forces.dump id x y z fx fy fz tqx tqy tqz "
    "modify format float %.17g sort id\n"
)

# what gran/lj logs at init about the neighbour list it uses
OWN_LIST = "Pair gran/lj neighbour list: its own"
LAMMPS_LIST = "Pair gran/lj neighbour list: LAMMPS's"
