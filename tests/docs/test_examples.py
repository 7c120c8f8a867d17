# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The Examples of every style page run: each page's example commands, after a small 2D scene of
grains (type 1) over two driven disks (type 2), or for a 3D style a small cell of spheres over a
base disk, then a short run, on the launcher, without an ERROR."""

import re
import subprocess
from pathlib import Path

import pytest

from analysis import engines

REPO = Path(__file__).resolve().parents[2]
PAGES = [
    "pair_gran_lj.md",
    "fix_flow_strata.md",
    "fix_flow_field.md",
    "fix_vibrate.md",
    "fix_base_contact.md",
    "fix_nve_disc.md",
    "check_variable.md",
    "fix_wall_cell.md",
]

# Groups and variables the examples name: grains, base, wall; the deck variables check_variable's
# examples test. Walls keep the grains in the box (it is non-periodic so that 'axis x' is allowed).
SCENE = """
variable s index 10
variable f index 0.5
variable strata index yes
variable out index out
variable w index 9.0
variable base_d index 0.33
variable dmax index 1.0
variable inputs index inputs
variable nlevels index 20
plugin load builtin
dimension 2
units lj
atom_style sphere
boundary f f p
comm_modify vel yes
region box block 0 20 0 20 -0.5 0.5
create_box 2 box
lattice sq 1.0
region grid block 2 18 5 8 -0.1 0.1 units box
create_atoms 1 region grid
create_atoms 2 single 10 1 0
create_atoms 2 single 3 12 0
set type 1*2 density/disc 1.27
group grains type 1
group base id 69
group wall id 70
velocity grains create 1.0 111 loop geom
pair_style gran/lj
pair_coeff * * 1.0 5.0 5.0 0.5
fix integrate grains nve/disc gravity 5.0
fix box all wall/reflect xlo EDGE xhi EDGE ylo EDGE yhi EDGE
timestep 0.005
"""

# The 3D styles' scene: two layers of spheres in a box from z = -1 to 1, bounded in z (fix
# wall/cell's walls stand at its faces), over one base disk (group base); gravity keeps them down.
SCENE_3D = """
plugin load builtin
dimension 3
units lj
atom_style sphere
boundary p f f
comm_modify vel yes
region box block 0 8 0 12 -1 1
create_box 2 box
lattice sc 1.0 origin 0.5 0.5 0.5
region grid block 0 8 3 5 -1 1 units box
create_atoms 1 region grid
create_atoms 2 single 4 1 0 units box
set type 1*2 density 1.9
group grains type 1
group base type 2
velocity grains create 1.0 111 loop geom
pair_style gran/lj
pair_coeff * * 1.0 5.0 5.0 0.5
fix integrate grains nve/sphere
fix gravity grains gravity 5.0 vector 0 -1 0
fix box grains wall/reflect ylo EDGE yhi EDGE
timestep 0.005
"""
SCENES_3D = {"fix_wall_cell.md"}


def examples(page: str) -> str:
    """The indented code of the page's Examples section."""
    text = (REPO / "docs" / page).read_text()
    section = re.search(r"^## Examples\n(.*?)(?=^## )", text, flags=re.M | re.S)
    assert section, f"docs/{page} has no Examples section"
    code = [line[4:] for line in section.group(1).splitlines() if line.startswith("    ")]
    assert code, f"docs/{page}: no example commands"
    return "\n".join(code)


@pytest.mark.parametrize("page", PAGES)
def test_examples_run(page, tmp_path):
    launcher = engines.paths()["launcher"]
    deck = tmp_path / "in.examples"
    deck.write_text((SCENE_3D if page in SCENES_3D else SCENE) + examples(page) + "\nrun 1200\n")
    run = subprocess.run(
        [launcher, "-in", deck.name],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        env=engines.mpi_env(),
    )
    output = run.stdout + run.stderr
    assert run.returncode == 0 and "ERROR" not in output, output[-3000:]
    assert "Loop time" in output
