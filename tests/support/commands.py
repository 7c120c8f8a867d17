# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The harness's command line as the tests start it: python3 -m analysis COMMAND ..., with its
output as text (and any other command the same way)."""

import subprocess
import sys

from analysis import engines


def run(cmd, cwd=engines.REPO, timeout=900, env=None) -> subprocess.CompletedProcess:
    """cmd (each part as its string) in cwd, with no input; stdout and stderr as text."""
    return subprocess.run(
        [str(c) for c in cmd],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
        stdin=subprocess.DEVNULL,
    )


def analysis(*args, cwd=engines.REPO, timeout=900, env=None) -> subprocess.CompletedProcess:
    """python3 -m analysis ARGS, as run() starts a command."""
    return run([sys.executable, "-m", "analysis", *args], cwd=cwd, timeout=timeout, env=env)
