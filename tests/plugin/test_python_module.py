# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The plugin from LAMMPS's own Python module on every PLUGIN host, as docs/python.md says: its
example (the scene deck through `from lammps import lammps`) runs with the command the page gives
for the host and writes the run's outputs, its log included, into the run directory; the values
it reads from LAMMPS agree with the run's summary.json; and the other host's plugin is refused
in Python with the ERROR that names both versions."""

import os
import re
import subprocess
from pathlib import Path

import pytest

from analysis import engines, results
from tests.support import hosts

PAGE = engines.REPO / "docs" / "python.md"


def example() -> str:
    """The indented code of the page's Example section."""
    text = PAGE.read_text()
    section = re.search(r"^## Example\n(.*?)(?=^## |\Z)", text, flags=re.M | re.S)
    assert section, "docs/python.md has no Example section"
    code = [line[4:] for line in section.group(1).splitlines() if line.startswith("    ")]
    assert any("lammps(" in line for line in code), "docs/python.md: no example code"
    return "\n".join(code) + "\n"


def host_environment(tag: str) -> dict:
    """The environment of the page's command for a host: its library and the Python module of
    its own source."""
    build = Path(engines.paths()["hosts"][tag]["build"])
    cache = dict(
        line.split("=", 1)
        for line in (build / "CMakeCache.txt").read_text().splitlines()
        if "=" in line and not line.startswith(("#", "//"))
    )
    prefix = Path(cache["CMAKE_INSTALL_PREFIX:PATH"])
    env = {**engines.mpi_env(), "LD_LIBRARY_PATH": str(prefix / cache["CMAKE_INSTALL_LIBDIR:PATH"])}
    env["PYTHONPATH"] = str(Path(cache["CMAKE_HOME_DIRECTORY:INTERNAL"]).parent / "python")
    env.pop("SAWTOOTH_BUILD", None)
    return env


def python(code: str, cwd: Path, env: dict):
    return subprocess.run(
        ["/usr/bin/python3", "-c", code],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
        stdin=subprocess.DEVNULL,
    )


def repository_code(tag: str) -> str:
    """The example with the repository's paths and the host's year in place of the page's."""
    code = example().replace("repo = Path.cwd()", f"repo = Path({str(engines.REPO)!r})")
    code = code.replace('year = "2025"', f"year = {tag!r}")
    return code.replace(
        'plugin = repo / "build" / "plugin" / year / "sawtoothplugin.so"',
        f"plugin = Path({engines.paths()['hosts'][tag]['plugin']!r})",
    )


@pytest.mark.parametrize("engine", hosts.PLUGIN_MODES)
def test_page_example_runs_in_the_python_module(engine, tmp_path):
    tag = engine.partition(":")[2]
    run = python(repository_code(tag), tmp_path, host_environment(tag))
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    out = tmp_path / "runs" / "python"
    summary = results.Summary.load(out).data
    assert summary["blocks_done"] == 3
    assert (
        summary["provenance"]["lammps_version"] == engines.paths()["hosts"][tag]["lammps_version"]
    )
    flow = re.search(r"^overall flow (\S+) \+- (\S+)$", run.stdout, re.M)
    assert flow, run.stdout
    assert float(flow.group(1)) == pytest.approx(summary["overall"]["v"], rel=1e-12)
    assert float(flow.group(2)) == pytest.approx(summary["overall"]["err"], rel=1e-12)
    assert re.search(r"^blocks done 3(\.0)?$", run.stdout, re.M), run.stdout
    # the log went with the other outputs: nothing in the working directory but runs/
    assert (out / "log.lammps").read_text().startswith("LAMMPS (")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs"]


@pytest.mark.parametrize("engine", hosts.PLUGIN_MODES)
def test_other_hosts_plugin_is_refused_in_python(engine, tmp_path):
    tag = engine.partition(":")[2]
    others = [t for t in engines.paths()["hosts"] if t != tag]
    if not others:
        pytest.skip("one PLUGIN host configured")
    other = engines.paths()["hosts"][others[0]]
    code = (
        "from lammps import lammps\n"
        "lmp = lammps(cmdargs=['-log', 'none', '-nocite'])\n"
        "try:\n"
        f"    lmp.command('plugin load {other['plugin']}')\n"
        "except Exception as e:\n"
        "    print('refused:', e)\n"
        "else:\n"
        "    print('loaded')\n"
    )
    run = python(code, tmp_path, host_environment(tag))
    text = run.stdout + run.stderr
    assert "loaded" not in run.stdout.split(), text[-2000:]
    mine = engines.paths()["hosts"][tag]["lammps_version"]
    assert f"it was built for LAMMPS {other['lammps_version']} (" in text, text[-2000:]
    assert f"but this LAMMPS is {mine} (" in text, text[-2000:]
    assert "undefined symbol" not in text
    assert os.listdir(tmp_path) == []
