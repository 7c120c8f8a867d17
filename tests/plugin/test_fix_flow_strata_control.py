# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The control file of a LAMMPS run (-var control FILE, fix flow/strata's control keyword): read
at every block end, 'stop' ends the run there as finished (ended_by control), without touching
its trajectory: the run stopped at cycle C equals, bit for bit up to C (positions, velocities,
the series, the block values), the same run made with cycles = C, serial and on 2 ranks, on the
launcher and every PLUGIN host. No file or an empty one lets the run go on; any other content
stops it with [control] naming the file and what it holds. The engine never writes or removes
the control file."""

import json
import time

import numpy as np
import pytest

from analysis import engines, lammps_files, results
from tests.support import hosts, scene

# blocks of 2 cycles after 2 of equilibration: the first block ends at cycle 4
PLANNED = dict(s=10, h=2, width=20, cycles=8, equilibrate=2, blocks=3)
SHORT = dict(PLANNED, cycles=4, blocks=1)
TRACK = (
    "dump track grains custom 50 ${out}/grains.dump id x y vx vy omegaz\n"
    "dump_modify track sort id format float %.17g\n"
)


def run(out, engine="launcher", ranks=1, **params):
    scene.needs(engine)
    return scene.run_scene(out, scene.deck_text(TRACK), engine=engine, np=ranks, **params)


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("engine", hosts.MODES)
def test_a_control_stop_is_the_run_of_that_length_bit_for_bit(engine, ranks, tmp_path):
    control = tmp_path / "control"
    control.write_text("stop\n")
    stopped = run(tmp_path / "stopped", engine, ranks, control=control, **PLANNED).check()
    run(tmp_path / "short", engine, ranks, **SHORT).check()
    assert stopped.returncode == 0 and control.read_text() == "stop\n"
    a, b = scene.summary(tmp_path / "stopped"), scene.summary(tmp_path / "short")
    assert a["status"] == "finished" and a["finished"] is True and a["stop"] is None
    assert (a["ended_by"], b["ended_by"]) == ("control", "cycles")
    assert a["cycles"] == 8 and a["cycles_done"] == b["cycles_done"] == 4
    assert a["blocks"] == 3 and a["blocks_done"] == b["blocks_done"] == 1
    assert a["step"] == b["step"] == 4 * a["steps_per_cycle"]
    assert a["overall"]["block_values"] == b["overall"]["block_values"]
    assert a["levels"] == b["levels"]
    sa = np.load(tmp_path / "stopped" / "series.npy")
    sb = np.load(tmp_path / "short" / "series.npy")
    assert sa.shape == sb.shape == (4, len(a["series"]["columns"])) and np.array_equal(sa, sb)
    steps_a, ga = lammps_files.read_dump_frames(tmp_path / "stopped" / "grains.dump")
    steps_b, gb = lammps_files.read_dump_frames(tmp_path / "short" / "grains.dump")
    assert np.array_equal(steps_a, steps_b) and steps_a[-1] == a["step"]
    for k in ("id", "x", "y", "vx", "vy", "omegaz"):
        assert np.array_equal(ga[k], gb[k]), k
    # the deck goes on after its run as after any: its last line says how far the run got
    assert "(1 of 3 blocks)" in stopped.stdout


def test_a_control_stop_keeps_only_its_last_restart_file(tmp_path):
    """restarts last: a run its control file ends is finished, and keeps the restart file of the
    block end it stopped at (cycle 4), not the one of cycle 3 it wrote before (restart_every 1)."""
    control = tmp_path / "control"
    control.write_text("stop\n")
    out = tmp_path / "run"
    scene.run_scene(out, control=control, restarts="last", restart_every=1, **PLANNED).check()
    s = scene.summary(out)
    assert s["ended_by"] == "control" and s["cycles_done"] == 4
    assert sorted(p.name for p in out.glob("restart.*")) == [f"restart.{4 * s['steps_per_cycle']}"]


@pytest.mark.parametrize(
    "content", [None, "", " \n\n", "\t"], ids=["none", "empty", "blank", "tab"]
)
def test_no_control_file_or_an_empty_one_lets_the_run_go_on(content, tmp_path):
    control = tmp_path / "control"
    if content is not None:
        control.write_text(content)
    scene.run_scene(tmp_path / "run", control=control, **PLANNED).check()
    s = scene.summary(tmp_path / "run")
    assert s["status"] == "finished" and s["ended_by"] == "cycles" and s["cycles_done"] == 8
    assert (control.read_text() == content) if content is not None else not control.exists()


@pytest.mark.parametrize("engine", hosts.MODES)
@pytest.mark.parametrize(
    "content, shown", [("stop now\n", "stop now"), ("STOP", "STOP"), ("go\x01", "go\\x01")]
)
def test_any_other_content_stops_the_run_naming_it(engine, content, shown, tmp_path):
    scene.needs(engine)
    control = tmp_path / "control"
    control.write_text(content)
    res = scene.run_scene(tmp_path / "run", engine=engine, control=control, **PLANNED)
    assert res.returncode != 0 and res.ending.kind == "control", res.output[-2000:]
    said = f"the control file '{control}' holds '{shown}'; allowed: stop"
    assert f"ERROR: [control] fix flow/strata: {said}" in res.output
    s = scene.summary(tmp_path / "run")
    assert (
        s["status"] == "stopped" and s["stop"]["tag"] == "control" and said in s["stop"]["message"]
    )
    assert s["blocks_done"] == 1 and control.read_text() == content


def test_a_control_path_that_cannot_be_read_stops_the_run(tmp_path):
    control = tmp_path / "control"
    control.mkdir()
    res = scene.run_scene(tmp_path / "run", control=control, **PLANNED)
    assert res.ending.kind == "control"
    assert f"cannot read the control file '{control}'" in res.output


@pytest.mark.parametrize("ranks", [1, 2])
def test_a_stop_written_while_the_run_goes_on_ends_it_at_the_next_block_end(ranks, tmp_path):
    """As the harness will do it: the file appears mid-run; the run ends finished, at a block
    end, with the cycles it ran and its exit status 0."""
    out, control = tmp_path / "run", tmp_path / "control"
    out.mkdir()
    v = dict(s=10, h=2, width=20, cycles=2000, equilibrate=0, blocks=1000, restart_every=100000)
    cmd = engines.get("launcher").scene_command(dict(v, control=control), out, ranks)
    proc = engines.start(cmd, out, out / "screen")
    try:
        end = time.time() + 120
        while time.time() < end:
            try:
                if json.loads((out / "summary.json").read_text())["blocks_done"] >= 2:
                    break
            except (OSError, ValueError, KeyError):
                pass
            assert proc.poll() is None, (out / "screen").read_text()[-2000:]
            time.sleep(0.05)
        control.write_text("stop\n")
        assert proc.wait(timeout=120) == 0, (out / "screen").read_text()[-2000:]
    finally:
        engines.stop(proc)
    s = results.Summary.load(out)
    assert s.finished and s.ended_by == "control" and s.stop is None
    assert s.blocks_done >= 2 and s.cycles_done == 2 * s.blocks_done < 2000
    assert s.data["step"] == s.cycles_done * s.data["steps_per_cycle"]
    assert len(s.series()["count"]) == s.cycles_done
