# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The reference kernel and the LAMMPS plugin share no code: no file of one includes, or names a
header of, the other, so that a bug in one shows up as a disagreement."""

import re
from pathlib import Path

from analysis import engines

REPO = Path(__file__).resolve().parents[2]
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)


def sources(room):
    return [p for p in (REPO / room).rglob("*") if p.suffix in (".h", ".hpp", ".cpp", ".cc")]


def headers(room):
    return {p.name for p in sources(room) if p.suffix in (".h", ".hpp")}


def test_rooms_have_sources():
    assert len(sources("plugin")) >= 5 and len(sources("reference")) >= 5


def test_reference_includes_nothing_of_the_plugin():
    plugin_headers = headers("plugin")
    for f in sources("reference"):
        for inc in INCLUDE.findall(f.read_text()):
            assert "plugin/" not in inc and Path(inc).name not in plugin_headers, (f, inc)


def lammps_headers():
    """The headers of LAMMPS's own src/ (the plugin's includes of LAMMPS, whatever their names)."""
    source = Path(engines.paths()["lammps_source"]) / "src"
    return {p.name for p in source.glob("*.h")}


def test_plugin_includes_nothing_of_the_reference():
    reference_headers = headers("reference") - lammps_headers()
    for f in sources("plugin"):
        for inc in INCLUDE.findall(f.read_text()):
            assert "sawtooth_ref" not in inc and "reference/" not in inc, (f, inc)
            assert Path(inc).name not in reference_headers, (f, inc)


def code_lines(path):
    return [l.split("#")[0] for l in path.read_text().splitlines() if l.split("#")[0].strip()]


def test_builds_do_not_cross():
    assert not any("plugin" in l for l in code_lines(REPO / "reference" / "CMakeLists.txt"))
    assert not any("reference" in l for l in code_lines(REPO / "plugin" / "CMakeLists.txt"))
