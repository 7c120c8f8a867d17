# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The kernel as a process, for the tests of how its runs end and what they leave: its command
line from a dict of options, a run to its end or one started in the background, and the files a
run writes, read with the readers of their formats (json, numpy)."""

import json
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from analysis import engines

# a scene of 40 grains over a base of 10 teeth: a cycle (400 steps) takes milliseconds
SMALL = dict(s=10, h=2, width=20)
# 160 grains: long enough for a signal or a second run to find it still running
LONGER = dict(s=20, h=4, width=40, cycles=4000, equilibrate=0, blocks=40)
STEPS_PER_CYCLE = 400  # round(1/(f dt)) at the defaults


def executable() -> str:
    kernel = engines.get("reference")
    if kernel.missing():
        pytest.skip(kernel.missing())
    return kernel.executable()


def command(out, **options) -> list:
    """sawtooth-ref --name value ... --out OUT."""
    words = [executable()]
    for name, value in options.items():
        words += [f"--{name}", str(value)]
    return words + ["--out", str(out)]


def run(out, timeout=120, cwd=None, **options) -> subprocess.CompletedProcess:
    """A kernel run to its end, its output captured."""
    return subprocess.run(
        command(out, **options),
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=cwd,
        stdin=subprocess.DEVNULL,
    )


def start(out, after_blocks=0, **options) -> subprocess.Popen:
    """A kernel run in the background, once its summary is written and says that `after_blocks`
    blocks are done (it is then running, and mid-run for after_blocks > 0)."""
    proc = subprocess.Popen(
        command(out, **options),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        stdin=subprocess.DEVNULL,
    )
    deadline = time.time() + 120
    file = Path(out) / "summary.json"
    while not (file.exists() and summary(out)["blocks_done"] >= after_blocks):
        assert proc.poll() is None, proc.communicate()
        assert time.time() < deadline, f"no summary with {after_blocks} blocks done after 120 s"
        time.sleep(0.02)
    return proc


def summary(out) -> dict:
    return json.loads((Path(out) / "summary.json").read_text())


def series(out) -> np.ndarray:
    """series.npy, read by numpy's own reader."""
    return np.load(Path(out) / "series.npy", allow_pickle=False)


def error_lines(output) -> list:
    return [line for line in output.splitlines() if line.startswith("ERROR: ")]
