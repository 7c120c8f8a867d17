# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The deck's domain decomposition: ranks side by side along x, whatever the box's shape. The
layer lies at the bottom of a box mostly empty above it; LAMMPS's own grid cuts a box taller than
wide along y, which leaves the upper ranks nearly idle."""

from tests.support import scene
from tests.support.scene import TINY


def test_a_narrow_tall_box_on_two_ranks_is_cut_along_x(tmp_path):
    # width 20 against a box about 30 high: LAMMPS alone would choose 1 by 2
    res = scene.run_scene(tmp_path, np=2, **dict(TINY, width=20)).check()
    assert "2 by 1 by 1 MPI processor grid" in res.stdout, res.stdout[-2000:]
