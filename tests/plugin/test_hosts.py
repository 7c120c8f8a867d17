# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The plugin on every configured PLUGIN host (LAMMPS 29 Sep 2021 and 4 Feb 2025): a short scene
with fix flow/strata runs in plugin mode and records its provenance and citation; another LAMMPS
version gives the same forces on the same state (1e-12) and scene statistics within the combined
block errors; a plugin compiled for one LAMMPS version refuses to run in another."""

import math
import re
import socket

import pytest
from scipy.stats import chi2

from analysis import engines, results
from analysis.lammps_files import read_dump
from tests.support import hosts
from tests.support.decks import FORCE_DUMP, HEADER_2D
from tests.support.packing import SETUP, dense_packing

DECK = engines.REPO / "inputs" / "in.sawtooth"
# 10 blocks of 20 cycles on a narrow layer: about 10 s per host, a flow several errors from zero
SCENE = dict(s=10, h=4, width=30, cycles=220, equilibrate=20, blocks=10)
FURTHER = hosts.PLUGIN_MODES[1:]
FIRST = hosts.PLUGIN_MODES[0].values[0]


def host_info(engine):
    return engines.paths()["hosts"][engine.partition(":")[2]]


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    """scene(engine) runs the scene once per host and module; returns (engines.Run, summary)."""
    done = {}

    def run(engine):
        if engine not in done:
            out = tmp_path_factory.mktemp(engine.replace(":", ""))
            res = engines.run_lammps(
                DECK, out, {**SCENE, "inputs": DECK.parent, "out": out}, engine=engine, cite=True
            ).check()
            done[engine] = res, results.Summary.load(out).data
        return done[engine]

    return run


@pytest.mark.parametrize("engine", hosts.PLUGIN_MODES)
def test_scene_runs_with_provenance_and_citation(scene, engine):
    res, summary = scene(engine)
    assert summary["blocks_done"] == SCENE["blocks"]
    v, err = summary["overall"]["v"], summary["overall"]["err"]
    assert math.isfinite(v) and 0 < err < 1, summary["overall"]
    prov = summary["provenance"]
    assert prov["version"] == engines.paths()["version"]
    assert re.fullmatch(r"[0-9a-f]{40}|unknown", prov["commit"]) and isinstance(prov["dirty"], bool)
    assert prov["lammps_version"] == host_info(engine)["lammps_version"]
    assert prov["host"] == socket.gethostname()
    cite = (res.cwd / "log.cite").read_text()
    assert "Levanon" in cite and "10.1103/PhysRevE.64.011304" in cite
    assert "sawtooth " + engines.paths()["version"] in res.stdout  # plugin info


@pytest.mark.parametrize("engine", FURTHER)
def test_scene_statistics_agree_with_first_host(scene, engine):
    """Chaos decorrelates the trajectories within a few cycles: the overall flow must agree within
    3 combined block standard errors, the level velocities jointly (chi-square over the levels
    held in every block, at the 99.9 % quantile)."""
    (_, a), (_, b) = scene(FIRST), scene(engine)
    va, ea = a["overall"]["v"], a["overall"]["err"]
    vb, eb = b["overall"]["v"], b["overall"]["err"]
    assert abs(va - vb) <= 3 * math.hypot(ea, eb), f"{FIRST}: {va}+-{ea}, {engine}: {vb}+-{eb}"
    z2 = [
        (la["v"] - lb["v"]) ** 2 / (la["err"] ** 2 + lb["err"] ** 2)
        for la, lb in zip(a["levels"], b["levels"])
        if la["blocks_used"] == lb["blocks_used"] == SCENE["blocks"]
        and min(la["count"], lb["count"]) > 1
        and la["err"] + lb["err"] > 0
    ]
    assert len(z2) >= 4 and sum(z2) <= chi2.ppf(0.999, len(z2)), z2


@pytest.mark.parametrize("engine", FURTHER)
def test_step0_forces_agree_with_first_host(lammps, tmp_path, engine):
    header = HEADER_2D.replace("boundary p p p", "boundary p f p")
    out = {}
    for m in (FIRST, engine):
        name = m.replace(":", "")
        (tmp_path / name).mkdir()
        dense_packing(tmp_path / name / "packing.data")
        lammps(
            header + SETUP + "run 0\n" + FORCE_DUMP, name=name, engine=m, variables={"newton": "on"}
        ).check()
        out[m] = read_dump(tmp_path / name / "forces.dump")
    a, b = out[FIRST], out[engine]
    assert (a["id"] == b["id"]).all() and abs(a["tqz"]).max() > 0
    scale = max(abs(a[k]).max() for k in ("fx", "fy", "tqz"))
    for k in ("fx", "fy", "tqz"):
        assert abs(a[k] - b[k]).max() <= 1e-12 * scale, k


@pytest.mark.parametrize("engine", FURTHER)
def test_plugin_of_another_version_is_refused(lammps, engine):
    """The first host's plugin in this host: no style may register, the run must not start."""
    res = lammps(
        "plugin load ${other}\npair_style gran/lj\n",
        variables={"other": host_info(FIRST)["plugin"]},
        engine=engine,
    )
    assert res.returncode != 0
    assert (
        "sawtoothplugin.so cannot be loaded: it was compiled for LAMMPS" in res.output
        or "undefined symbol" in res.output
    ), res.output[-1500:]
