# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The plugin on every configured PLUGIN host (LAMMPS 29 Sep 2021 and 4 Feb 2025): a short scene
with fix flow/strata runs in plugin mode and records its provenance and its citation (the
software and the paper, as CITATION.cff says); another LAMMPS version gives the same forces on the
same state (1e-12) and scene statistics within the combined block errors; each host's plugin
loaded into every other host stops with one ERROR naming both versions, from a loader that needs
no C++ symbol of LAMMPS; LAMMPS_PLUGIN_PATH loads the plugin at start-up with no failure line."""

import itertools
import math
import re
import socket
import subprocess
from pathlib import Path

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
    cff = (engines.REPO / "CITATION.cff").read_text()
    version = re.search(r"^version: (\S+)$", cff, re.M).group(1)
    assert version == engines.paths()["version"], "CITATION.cff and the build disagree"
    assert f"sawtooth {version}" in cite and "laboratory for vibrated granular ratchets" in cite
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


def host_param(tag, *values, id):
    """A parameter that runs in the ctest entry of host tag (its lammps<year> marker)."""
    first = next(iter(engines.paths().get("hosts", {})), None)
    marks = [] if tag == first else [getattr(pytest.mark, f"lammps{tag}")]
    return pytest.param(*values, id=id, marks=marks)


def host_pairs():
    """(plugin's host, loading host) for every ordered pair of configured hosts."""
    tags = list(engines.paths().get("hosts", {}))
    return [
        host_param(b, a, b, id=f"{a}_plugin_in_{b}") for a, b in itertools.permutations(tags, 2)
    ]


def autoloading_hosts():
    """The configured hosts that autoload plugins (LAMMPS 2025 on; 29 Sep 2021 has no autoload)."""
    tags = [t for t in engines.paths().get("hosts", {}) if int(t) >= 2025]
    return [host_param(t, t, id=t) for t in tags] or [
        pytest.param(None, marks=pytest.mark.skip(reason="no PLUGIN host of 2025 or later"))
    ]


@pytest.mark.parametrize("plugin_of, host", host_pairs())
def test_plugin_of_another_version_stops_with_one_error_naming_both(lammps, plugin_of, host):
    """No style registers and the deck stops at the load, with one ERROR that names the plugin's
    LAMMPS version and the host's: no dynamic loader message, no later 'Unknown command'."""
    hosts_ = engines.paths()["hosts"]
    res = lammps(
        "plugin load ${other}\npair_style gran/lj\n",
        variables={"other": hosts_[plugin_of]["plugin"]},
        engine=f"plugin:{host}",
    )
    assert res.returncode != 0
    errors = [l for l in res.output.splitlines() if l.startswith("ERROR")]
    assert len(errors) == 1, res.output[-2000:]
    theirs, mine = hosts_[plugin_of]["lammps_version"], hosts_[host]["lammps_version"]
    assert f"it was built for LAMMPS {theirs} (" in errors[0], errors[0]
    assert f"but this LAMMPS is {mine} (" in errors[0], errors[0]
    assert "undefined symbol" not in res.output and "Unknown command" not in res.output


def test_loader_needs_no_cpp_symbol_of_lammps():
    """What lets the version check run in any LAMMPS: the plugin's loader leaves only C functions
    of LAMMPS to the dynamic loader (mangled names differ between versions); the styles beside
    it need LAMMPS's C++ classes."""
    for host in engines.paths()["hosts"].values():
        loader = Path(host["plugin"])
        undefined = subprocess.run(
            ["nm", "-uD", loader], capture_output=True, text=True, check=True
        ).stdout
        assert "lammps_version" in undefined and "LAMMPS_NS" not in undefined, undefined
        styles = subprocess.run(
            ["nm", "-uD", loader.parent / "sawtoothstyles.so"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        assert "LAMMPS_NS" in styles


@pytest.mark.parametrize("tag", autoloading_hosts())
def test_plugin_path_loads_the_plugin_without_a_failure_line(tmp_path, tag):
    """LAMMPS 2025 loads *plugin.so of LAMMPS_PLUGIN_PATH at start-up (and after 'clear'): the
    scene deck runs without -var plugin, and nothing in its output reports a failed load. The
    directory holds a symbolic link to the loader, which finds the styles beside its target."""
    host = engines.paths()["hosts"][tag]
    plugins = tmp_path / "plugins"
    plugins.mkdir()
    (plugins / "sawtoothplugin.so").symlink_to(host["plugin"])
    variables = dict(SCENE, cycles=30, equilibrate=10, blocks=2, out=tmp_path / "out")
    run = subprocess.run(
        [host["lmp"], "-in", DECK, "-var", "inputs", DECK.parent, "-nocite"]
        + [w for k, v in variables.items() for w in ("-var", k, str(v))],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
        env={**engines.mpi_env(), "LAMMPS_PLUGIN_PATH": str(plugins)},
    )
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert f"Loaded 1 plugins from {plugins}" in run.stdout
    assert "failed" not in run.stdout + run.stderr and "ERROR" not in run.stdout
    assert results.Summary.load(tmp_path / "out").data["blocks_done"] == 2
