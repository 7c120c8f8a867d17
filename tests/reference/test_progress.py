# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A run reports its progress and rewrites its summary at least once a minute (at a cycle's
end), so that a long run shows it is alive and how long it has left; a short run stays quiet."""

import re
import signal
import subprocess
import time

import pytest

from tests.reference import kernel

PROGRESS = re.compile(
    r"^\[sawtooth-ref\] step (\d+) of (\d+) \(cycle (\d+) of (\d+)\): \d+ steps/s, "
    r"about \d+(\.\d)? (s|min|h) left$"
)


def test_a_short_run_prints_no_progress_line(tmp_path):
    res = kernel.run(tmp_path, **kernel.SMALL, cycles=6, equilibrate=0, blocks=2)
    assert res.returncode == 0
    lines = res.stderr.splitlines()
    assert lines and all(line.startswith("[sawtooth-ref] block ") for line in lines), lines


@pytest.mark.long
def test_a_long_run_reports_its_progress_and_rewrites_its_summary_within_a_minute(tmp_path):
    # 900 grains and one block of 5000 cycles: no block ends in the first minutes
    options = dict(s=20, h=10, width=90, cycles=5000, equilibrate=0, blocks=1)
    proc = subprocess.Popen(
        kernel.command(tmp_path, **options),
        stderr=subprocess.PIPE,
        text=True,
        stdout=subprocess.DEVNULL,
    )
    start = time.time()
    try:
        line = proc.stderr.readline().strip()
        waited = time.time() - start
        m = PROGRESS.match(line)
        assert m, line
        step, total, cycle, cycles = map(int, m.group(1, 2, 3, 4))
        assert (total, cycles) == (5000 * kernel.STEPS_PER_CYCLE, 5000)
        assert step == cycle * kernel.STEPS_PER_CYCLE, "at a cycle's end"
        assert 60 <= waited < 120, waited
        s = kernel.summary(tmp_path)
        assert (s["status"], s["blocks_done"], s["step"]) == ("running", 0, step)
        assert s["process"]["updated"] > s["process"]["started"]
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=60)
