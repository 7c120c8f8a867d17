# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Every style the plugin registers says in its info which sawtooth it is (LAMMPS prints the info
of each style it loads): the project's version, as the build records it."""

import re

import pytest

from analysis import engines
from tests.support import hosts

# pair gran/lj; fix flow/strata, flow/field, vibrate, base/contact, wall/cell, nve/disc;
# check_variable, default_log
STYLES = 9


@pytest.mark.parametrize("engine", hosts.PLUGIN_MODES)
def test_every_style_info_carries_the_project_version(engine, tmp_path):
    res = engines.run_lammps(
        f"include {engines.INPUTS}/styles.lmp\n", tmp_path, engine=engine
    ).check()
    loaded = re.findall(r"^Loading plugin: (.*)$", res.stdout, re.M)
    assert len(loaded) == STYLES, res.stdout[-2000:]
    version = engines.paths()["version"]
    for info in loaded:
        assert f"(sawtooth {version}) by " in info, info
