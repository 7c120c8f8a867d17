# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The control file (--control): read at every block end, 'stop' ends the run there as finished
(ended_by control); anything else stops it as control. The kernel goes on in the same process, so
a run stopped at cycle C is, bit for bit, the run of C cycles, and a run of 2C cycles is, bit for
bit up to C, the run of C cycles: the trajectory, the series, the blocks."""

from tests.reference import kernel

# the physics and files two runs share; a frame at every cycle's end
SAME = dict(kernel.SMALL, equilibrate=2, every=kernel.STEPS_PER_CYCLE)
# what a summary says of the physics and the measurement (not of the plan, time or process)
MEASURED = ["overall", "levels", "levels_used", "above_fraction", "blocks_done", "block_cycles"]
MEASURED += ["cycles_done", "steps_done", "step", "grains", "base_disks", "steps_per_cycle"]


def write_control(path, text):
    path.write_text(text)
    return path.stat().st_mtime_ns


def test_stop_ends_the_run_at_the_next_block_end_as_finished(tmp_path):
    control = tmp_path / "control"
    stamp = write_control(control, "stop\n")
    res = kernel.run(tmp_path, **SAME, cycles=20, blocks=6, control=control)
    assert res.returncode == 0, res.stderr[-2000:]
    s = kernel.summary(tmp_path)
    assert (s["status"], s["finished"], s["stop"], s["ended_by"]) == (
        "finished",
        True,
        None,
        "control",
    )
    assert (s["cycles"], s["cycles_done"], s["blocks_done"], s["blocks"]) == (20, 5, 1, 6)
    assert len(kernel.series(tmp_path)) == 5
    assert f"ended by the control file {control} after 5 of 20 cycles" in res.stdout
    assert control.read_text() == "stop\n" and control.stat().st_mtime_ns == stamp


def test_without_a_stop_the_run_ends_by_its_cycles(tmp_path):
    res = kernel.run(tmp_path, **SAME, cycles=8, blocks=3, control=tmp_path / "missing")
    assert res.returncode == 0, res.stderr[-2000:]
    s = kernel.summary(tmp_path)
    assert (s["ended_by"], s["cycles_done"], s["parameters"]["control"]) == (
        "cycles",
        8,
        str(tmp_path / "missing"),
    )


def test_a_control_file_holding_anything_else_stops_the_run_as_control(tmp_path):
    control = tmp_path / "control"
    stamp = write_control(control, "go on\n")
    res = kernel.run(tmp_path, **SAME, cycles=8, blocks=3, control=control)
    assert res.returncode == 1
    message = (
        f"the control file '{control}' holds 'go on'; allowed: stop (the run ends at this block "
        "end), or nothing"
    )
    assert kernel.error_lines(res.stderr) == [f"ERROR: [control] sawtooth-ref: {message}"]
    s = kernel.summary(tmp_path)
    assert s["status"] == "stopped" and s["stop"] == {"tag": "control", "message": message}
    assert s["blocks_done"] == 1 and s["ended_by"] is None
    assert control.read_text() == "go on\n" and control.stat().st_mtime_ns == stamp


def run_files(out):
    return {
        name: (out / name).read_bytes()
        for name in ("traj.txt", "series.npy", "strata.dat", "final.data")
    }


def test_a_run_stopped_at_cycle_c_is_the_run_of_c_cycles_bit_for_bit(tmp_path):
    # 160 grains, blocks of 100 cycles: the file is written while the run is well under way and
    # read at a later block end
    stopped, plain = tmp_path / "stopped", tmp_path / "plain"
    longer = dict(kernel.LONGER, every=kernel.STEPS_PER_CYCLE)
    files = lambda out: dict(trajectory=out / "traj.txt", write_data=out / "final.data")
    proc = kernel.start(stopped, after_blocks=1, **longer, **files(stopped), control=stopped / "c")
    write_control(stopped / "c", "stop")
    proc.communicate(timeout=600)
    assert proc.returncode == 0
    a = kernel.summary(stopped)
    assert a["ended_by"] == "control" and 1 <= a["blocks_done"] < longer["blocks"]
    cycles = a["cycles_done"]
    assert cycles == a["blocks_done"] * a["block_cycles"]

    plain_options = dict(longer, cycles=cycles, blocks=a["blocks_done"])
    kernel.run(plain, timeout=600, **plain_options, **files(plain)).check_returncode()
    b = kernel.summary(plain)
    assert b["ended_by"] == "cycles"
    assert {k: a[k] for k in MEASURED} == {k: b[k] for k in MEASURED}
    assert run_files(stopped) == run_files(plain)


def test_a_run_of_2c_cycles_is_the_run_of_c_cycles_bit_for_bit_up_to_c(tmp_path):
    short, long_ = tmp_path / "c", tmp_path / "2c"
    c = 12  # blocks of 2 cycles after 2 discarded: 5 blocks, then 11
    for out, cycles, blocks in ((short, c, 5), (long_, 2 * c, 11)):
        kernel.run(
            out, **SAME, cycles=cycles, blocks=blocks, trajectory=out / "traj.txt"
        ).check_returncode()
    a, b = kernel.summary(short), kernel.summary(long_)
    assert a["overall"]["block_values"] == b["overall"]["block_values"][:5]
    assert (kernel.series(long_)[:c] == kernel.series(short)).all()
    assert kernel.series(long_)[:c].tobytes() == kernel.series(short).tobytes()
    strata = (short / "strata.dat").read_text()
    assert (long_ / "strata.dat").read_text().startswith(strata) and strata.count("\n") > 20
    last_step = c * kernel.STEPS_PER_CYCLE
    frames = lambda out: [
        l
        for l in (out / "traj.txt").read_text().splitlines()
        if l.startswith("#") or int(l.split()[0]) <= last_step
    ]
    assert frames(long_) == frames(short) and len(frames(short)) == 1 + 40 * (c + 1)


def test_the_control_file_is_never_written_or_removed(tmp_path):
    # the harness owns it; its name here is one the clean start of a new run into the directory
    # would otherwise take for an earlier run's restart file (restart.*)
    control = tmp_path / "restart.control"
    stamp = write_control(control, "")
    for _ in range(2):
        kernel.run(tmp_path, **SAME, cycles=4, blocks=1, control=control).check_returncode()
    assert control.read_text() == "" and control.stat().st_mtime_ns == stamp
