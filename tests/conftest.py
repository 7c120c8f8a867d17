"""pytest set-up shared by every test room: the repository on sys.path, the 'long' marker, and a
fixture that runs LAMMPS decks in a fresh directory."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import engines  # noqa: E402


def pytest_configure(config):
    config.addinivalue_line("markers", "long: long physics runs, not part of the default suite")


@pytest.fixture
def lammps(tmp_path):
    """lammps(deck, name='run', **kw) runs a deck in tmp_path/name and returns the Result."""
    def run(deck, name="run", **kw):
        return engines.run_lammps(deck, tmp_path / name, **kw)
    return run
