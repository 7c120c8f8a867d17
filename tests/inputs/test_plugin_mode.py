# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The scene deck in a PLUGIN host: with the plugin it measures what the launcher measures; a
host started without the plugin stops before any output."""

import numpy as np
import pytest

from analysis import engines
from tests.support import scene


def test_plugin_mode_runs_the_deck(tmp_path):
    v = dict(s=10, h=2, width=30, cycles=3, equilibrate=1, blocks=2)
    scene.run_scene(tmp_path / "launcher", **v).check()
    scene.run_scene(tmp_path / "plugin", engine="plugin", **v).check()
    a, b = scene.summary(tmp_path / "launcher"), scene.summary(tmp_path / "plugin")
    assert np.allclose(
        a["overall"]["block_values"], b["overall"]["block_values"], rtol=0, atol=1e-6
    )
    assert [l["count"] for l in a["levels"]] == [l["count"] for l in b["levels"]]


def test_plugin_host_without_plugin_stops(tmp_path):
    plugin = engines.get("plugin")
    if plugin.missing():
        pytest.skip(plugin.missing())
    host = plugin.host()["lmp"]
    run = engines.execute(
        [
            host,
            "-in",
            scene.DECK,
            "-var",
            "inputs",
            scene.INPUTS,
            "-var",
            "out",
            tmp_path,
            "-nocite",
            "-log",
            "none",
        ],
        tmp_path,
        120,
    )
    assert run.returncode != 0 and run.ending.kind == "error"
    assert not (tmp_path / "summary.json").exists()
