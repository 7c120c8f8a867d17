# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The engines the plugin tests run on, as pytest parameters: the launcher and the plugin in every
configured PLUGIN host ('plugin:<year>'). Every host but the first carries the marker
lammps<year>, which tests/CMakeLists.txt uses to run each host in its own ctest entry."""

import pytest

from analysis import engines


def _plugin_modes():
    try:
        tags = list(engines.paths().get("hosts", {}))
    except FileNotFoundError:
        tags = []
    if not tags:  # no host configured: the tests then fail, saying so
        return [pytest.param("plugin", id="plugin")]
    return [
        pytest.param(
            f"plugin:{t}",
            id=f"plugin{t}",
            marks=[] if k == 0 else [getattr(pytest.mark, f"lammps{t}")],
        )
        for k, t in enumerate(tags)
    ]


PLUGIN_MODES = _plugin_modes()
MODES = [pytest.param("launcher", id="launcher")] + PLUGIN_MODES
