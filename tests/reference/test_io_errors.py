# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A full disk, simulated by a file-size limit (ulimit -f, with SIGXFSZ ignored so that the write
fails instead of the signal killing the run): the run stops with tag io_error naming the file and
the system's error, its summary says so, and every file it leaves is whole."""

import resource
import signal
import subprocess

from tests.reference import kernel

GRAINS = 40  # kernel.SMALL


def limited(kbytes):
    """preexec_fn: files of at most kbytes KiB, and a write past it fails with EFBIG."""

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (kbytes * 1024, kbytes * 1024))
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)

    return limit


def run_limited(out, kbytes, **options):
    return subprocess.run(
        kernel.command(out, **options),
        capture_output=True,
        text=True,
        timeout=120,
        preexec_fn=limited(kbytes),
        stdin=subprocess.DEVNULL,
    )


def test_a_trajectory_that_fills_the_disk_stops_the_run_as_io_error(tmp_path):
    traj = tmp_path / "traj.txt"
    # 40 grains x about 100 bytes a frame: the limit falls in the 30th frame or so
    options = dict(kernel.SMALL, cycles=20, equilibrate=0, blocks=4, trajectory=traj, every=100)
    res = run_limited(tmp_path, 100, **options)
    assert res.returncode == 1, res.stderr[-2000:]
    message = f"cannot write '{traj}': File too large"
    assert kernel.error_lines(res.stderr) == [f"ERROR: [io_error] sawtooth-ref: {message}"]
    s = kernel.summary(tmp_path)
    assert s["status"] == "stopped" and s["stop"] == {"tag": "io_error", "message": message}
    # whole frames only: the header, then GRAINS lines of 7 numbers a frame
    lines = traj.read_text().splitlines()
    assert lines[0].startswith("# step id") and (len(lines) - 1) % GRAINS == 0
    assert all(len(line.split()) == 7 for line in lines[1:])
    assert s["step"] == int(lines[-1].split()[0]) + 100, "stopped at the frame it could not write"


def test_a_summary_that_cannot_be_written_is_an_io_error_and_leaves_no_part(tmp_path):
    # 2 KiB: the first summary (about 5 KiB) does not fit
    res = run_limited(tmp_path, 2, **dict(kernel.SMALL, cycles=2, equilibrate=0, blocks=1))
    assert res.returncode == 1
    assert kernel.error_lines(res.stderr) == [
        f"ERROR: [io_error] sawtooth-ref: cannot write '{tmp_path}/summary.json': File too large"
    ], res.stderr[-2000:]
    assert not (tmp_path / "summary.json").exists()
    assert not list(tmp_path.glob("*.tmp")), "no half-written temporary file is left"
