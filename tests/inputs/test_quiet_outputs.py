# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The deck's outputs are lean: the base is built in a few commands, so the log does not grow
with the number of base disks and says nothing per disk; the progress columns have names; the
trajectory frames hold the grains only unless dump_base asks for the base; restart files follow
the restarts policy (none, every one, or the last one of a finished run)."""

import re

import numpy as np

from analysis import lammps_files
from tests.support import scene

SMALL = dict(h=1, width=30, cycles=4, equilibrate=2, blocks=2)


def test_the_log_does_not_grow_with_the_base(tmp_path):
    sizes = {}
    for s in (5, 30):  # 150 and 660 base disks: a line per disk would add thousands of bytes
        res = scene.run_scene(tmp_path / f"s{s}", s=s, **SMALL).check()
        disks = int(re.search(r"base disks = (\d+)", res.stdout).group(1))
        log = (tmp_path / f"s{s}" / "log.lammps").read_text()
        assert "Created 1 atoms" not in log and log.count("Reading data file") == 1
        assert f"  {disks} atoms\n" in log  # read_data's count: one command for the whole base
        assert not (tmp_path / f"s{s}" / "base.data").exists()
        sizes[s] = (disks, len(log))
    (d5, n5), (d30, n30) = sizes[5], sizes[30]
    assert d30 - d5 > 400 and abs(n30 - n5) < 300, sizes


def test_progress_columns_have_names(tmp_path):
    scene.run_scene(tmp_path, s=10, **SMALL).check()
    thermo = lammps_files.read_thermo(tmp_path / "log.lammps")
    assert list(thermo) == [
        "Step",
        "v_cycle",
        "CPU",
        "CPULeft",
        "v_T_grains",
        "v_flow",
        "v_blocks_done",
        "v_pairs",
    ]
    assert thermo["v_blocks_done"][-1] == SMALL["blocks"] and thermo["v_pairs"].min() > 0
    log = (tmp_path / "log.lammps").read_text()
    m = re.search(r"gran/lj neighbour list: (\d+) pairs at the last step", log)
    assert m and int(m.group(1)) == thermo["v_pairs"][-1]


def test_trajectory_frames_hold_the_grains_unless_asked_for_the_base(tmp_path):
    counts = {}
    for dump_base in ("no", "yes"):
        out = tmp_path / dump_base
        res = scene.run_scene(out, s=10, dump_every=400, dump_base=dump_base, **SMALL).check()
        grains = int(re.search(r"grains = (\d+)", res.stdout).group(1))
        disks = int(re.search(r"base disks = (\d+)", res.stdout).group(1))
        _, frames = lammps_files.read_dump_frames(out / "trajectory.dump")
        counts[dump_base] = (frames["type"].shape[1], set(np.unique(frames["type"])))
        expected = grains if dump_base == "no" else grains + disks
        assert counts[dump_base][0] == expected, counts
    assert counts["no"][1] == {1} and counts["yes"][1] == {1, 2}


def test_restart_policy(tmp_path):
    kept = {}
    for policy in ("none", "all", "last"):
        scene.run_scene(tmp_path / policy, s=10, restarts=policy, **SMALL).check()
        kept[policy] = sorted(p.name for p in (tmp_path / policy).glob("restart.*"))
    # blocks of one cycle after two of equilibration: block ends at steps 1200 and 1600
    assert kept == {"none": [], "all": ["restart.1200", "restart.1600"], "last": ["restart.1600"]}
