# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A run ended from outside by a signal it can catch (SIGTERM first of all: a Slurm time limit
sends it) stops at the next step boundary with its summary and series written and says so:
status stopped, tag signal, the signal and the step named, a non-zero exit; a reader can tell it
from a live run."""

import signal

import pytest

from tests.reference import kernel


@pytest.mark.parametrize("name", ["SIGTERM", "SIGINT", "SIGHUP", "SIGUSR1"])
def test_a_signal_stops_the_run_with_its_summary_and_series(tmp_path, name):
    number = getattr(signal, name)
    proc = kernel.start(tmp_path, after_blocks=1, **kernel.LONGER)
    started = kernel.summary(tmp_path)
    proc.send_signal(number)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + number, (proc.returncode, err[-2000:])

    s = kernel.summary(tmp_path)
    assert s["status"] == "stopped" and s["finished"] is False and s["ended_by"] is None
    step = s["step"]
    assert 0 < step < kernel.LONGER["cycles"] * kernel.STEPS_PER_CYCLE
    assert s["stop"] == {"tag": "signal", "message": f"stopped by {name} at step {step}"}
    assert kernel.error_lines(err) == [f"ERROR: [signal] sawtooth-ref: {s['stop']['message']}"]
    # the whole cycles before the stop, every one in the series
    assert s["cycles_done"] == step // kernel.STEPS_PER_CYCLE == len(kernel.series(tmp_path))
    assert s["series"]["cycles"] == s["cycles_done"]
    # the same process, updated at the stop
    assert s["process"]["pid"] == proc.pid == started["process"]["pid"]
    assert s["process"]["started"] == started["process"]["started"]
    assert s["process"]["updated"] >= started["process"]["updated"]
