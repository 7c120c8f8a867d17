# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""One run per output directory: a second run into a directory a live run holds stops at once as
busy, naming the holder, and touches nothing of it; a new run into a used directory starts clean,
removing (and naming) the files an earlier run left that would look like its own, and nothing
else."""

import signal

from tests.reference import kernel


def test_a_second_run_into_a_live_runs_directory_is_busy_and_touches_nothing(tmp_path):
    first = kernel.start(tmp_path, **kernel.LONGER)
    try:
        before = kernel.summary(tmp_path)
        second = kernel.run(tmp_path, **kernel.SMALL, cycles=2, equilibrate=0, blocks=1)
        assert second.returncode == 4, second.stderr[-2000:]
        assert kernel.error_lines(second.stderr) == [
            f"ERROR: [busy] sawtooth-ref: another run (pid {first.pid} on host "
            f"{before['process']['host']}) is writing into {tmp_path}"
        ]
        assert not second.stdout, "the refused run prints nothing else"
        after = kernel.summary(tmp_path)
        assert after["run_id"] == before["run_id"] and after["status"] == "running"
        assert after["parameters"]["h"] == kernel.LONGER["h"]
    finally:
        first.send_signal(signal.SIGTERM)
        first.communicate(timeout=60)
    s = kernel.summary(tmp_path)
    assert s["run_id"] == before["run_id"] and s["stop"]["tag"] == "signal"
    assert len(kernel.series(tmp_path)) == s["cycles_done"]


def test_a_used_directory_starts_clean_and_the_log_names_what_was_removed(tmp_path):
    earlier = ["summary.json", "strata.dat", "series.npy", "restart.400", "restart.800"]
    earlier += ["snapshot.dump", "trajectory.dump", "summary.json.tmp"]
    for name in earlier:
        (tmp_path / name).write_text('{"status": "finished"}\n')
    kept = {"control": "", "notes.txt": "mine\n", "restarts.txt": "mine\n"}
    for name, text in kept.items():
        (tmp_path / name).write_text(text)
    # no levels (no strata.dat of its own), and a stop at f = 2 (step 525) before its first block
    # (step 900)
    options = dict(f=2.0, cycles=10, equilibrate=8, blocks=2, strata="no")
    res = kernel.run(tmp_path, **options, control=tmp_path / "control")
    assert kernel.error_lines(res.stderr)[0].startswith("ERROR: [step_limit] "), res.stderr[-2000:]
    removed = ", ".join(str(tmp_path / name) for name in sorted(earlier))
    assert f"removed what an earlier run left: {removed}\n" in res.stdout, res.stdout
    left = {p.name for p in tmp_path.iterdir()}
    assert left == {".lock", "summary.json", "series.npy"} | set(kept), left
    for name, text in kept.items():
        assert (tmp_path / name).read_text() == text
    s = kernel.summary(tmp_path)
    assert s["status"] == "stopped" and s["blocks_done"] == 0


def test_a_refused_run_touches_no_directory(tmp_path):
    out = tmp_path / "never"
    res = kernel.run(out, dt=1e-12)
    assert res.returncode == 2
    assert not out.exists()
