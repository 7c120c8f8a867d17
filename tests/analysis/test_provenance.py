# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Provenance: what the harness records in sweep.json (Engine.provenance) and what the reference
kernel records in summary.json name the version, the commit of the source tree the engines were
built from, the LAMMPS version of each engine and the machine."""

import re
import shutil
import socket
import subprocess

import pytest

from analysis import engines


def source_commit():
    src = engines.paths()["source_dir"]
    if not shutil.which("git"):
        pytest.skip("git is not installed: the build records commit 'unknown'")
    proc = subprocess.run(["git", "-C", src, "rev-parse", "HEAD"], capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.skip(f"{src} is not a git checkout: the build records commit 'unknown'")
    return proc.stdout.strip()


def engine_names():
    hosts = list(engines.paths().get("hosts", {}))
    return ["launcher", "reference"] + [f"plugin:{t}" for t in hosts]


@pytest.mark.parametrize("engine", engine_names())
def test_provenance_names_version_commit_lammps_and_host(engine):
    p = engines.get(engine).provenance()
    assert p["version"] == engines.paths()["version"] and p["engine"] == engine
    assert p["commit"] == source_commit(), "the engines were built from another commit: rebuild"
    assert isinstance(p["dirty"], bool)
    assert p["host"] == socket.gethostname()
    if engine == "reference":
        assert p["lammps_version"] is None
    elif engine == "launcher":
        assert re.fullmatch(r"\d{1,2} [A-Z][a-z]{2} \d{4}", p["lammps_version"]), p
    else:
        assert (
            p["lammps_version"]
            == engines.paths()["hosts"][engine.partition(":")[2]]["lammps_version"]
        )


def test_reference_summary_records_provenance(tmp_path):
    run = engines.get("reference").run_scene(
        {"h": 1, "s": 10, "cycles": 3, "equilibrate": 1, "blocks": 2}, tmp_path
    )
    prov = run.check().summary().provenance
    assert prov == {
        "version": engines.paths()["version"],
        "commit": source_commit(),
        "dirty": prov["dirty"],
        "lammps_version": None,
        "host": socket.gethostname(),
    }
    assert isinstance(prov["dirty"], bool)
