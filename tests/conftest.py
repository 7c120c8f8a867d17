# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""pytest set-up shared by every test room: the repository on sys.path, the 'long' marker and one
marker per further PLUGIN host (tests/support/hosts.py), a fixture that runs LAMMPS decks in a
fresh directory, and the short run of the scene deck that the deck's and fix flow/strata's tests
share."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import engines  # noqa: E402
from tests.support import scene  # noqa: E402


def pytest_configure(config):
    config.addinivalue_line("markers", "long: long physics runs, not part of the default suite")
    try:
        tags = list(engines.paths().get("hosts", {}))
    except FileNotFoundError:
        tags = []
    for tag in tags[1:]:
        config.addinivalue_line("markers", f"lammps{tag}: runs on the PLUGIN host of LAMMPS {tag}")


@pytest.fixture
def lammps(tmp_path):
    """lammps(deck, name='run', **kw) runs a deck in tmp_path/name and returns its engines.Run."""

    def run(deck, name="run", **kw):
        return engines.run_lammps(deck, tmp_path / name, **kw)

    return run


@pytest.fixture(scope="session")
def short_run(tmp_path_factory):
    """scene.ShortRun, run once per session."""
    return scene.ShortRun(tmp_path_factory.mktemp("short_run"))
