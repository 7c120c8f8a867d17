# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The plugin-only build needs nlohmann-json (fix flow/strata writes its summary with it): without
it, configuring stops at once with a message that names the package to install."""

import subprocess
from pathlib import Path

from analysis import engines


def test_plugin_only_build_without_nlohmann_json_says_what_to_install(tmp_path):
    host = list(engines.paths()["hosts"].values())[-1]
    proc = subprocess.run(
        [
            "cmake",
            "-S",
            Path(engines.paths()["source_dir"]) / "plugin",
            "-B",
            tmp_path / "build-plugin",
            f"-DLAMMPS_BUILD_DIR={host['build']}",
            "-DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON",  # as on a machine without it
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out[-2000:]
    assert "nlohmann-json 3.9 or later was not found" in out and "nlohmann-json3-dev" in out, out
