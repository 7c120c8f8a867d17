# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""How a LAMMPS run of the scene deck ends when something from outside ends it, as fix
flow/strata keeps the run contract (docs/fix_flow_strata.md), on the launcher and every PLUGIN
host, serial and on 2 MPI ranks: a caught signal stops the run at a step boundary with its
summary, series and a whole last restart file, and a non-zero exit; a restart file cut short by a
full disk (a file-size limit), or a summary that cannot be written, is an io_error, never a
finished run, and so is the base's data file a full disk cuts short (before LAMMPS reads it); a
second run into a directory another run holds stops [busy] and touches nothing; a new run into a
used directory first removes what an earlier run left there (never the control file or other
files); the summary names the process (host, pid, start, last update) and is refreshed at least
every heartbeat."""

import json
import os
import re
import resource
import signal
import socket
import subprocess
import time
from datetime import datetime, timezone
from pathlib import Path

import pytest

from analysis import engines, results
from tests.support import decks, hosts, scene
from tests.support.decks import LOAD_STYLES

# a run long enough to be caught mid-way on a busy machine (blocks of 10 cycles: a summary
# every 10 cycles); restart files only where the signal asks for the last one
LONG = dict(s=10, h=2, width=20, cycles=20000, equilibrate=0, blocks=2000, restart_every=100000)
TINY = dict(s=10, h=2, width=20, cycles=6, equilibrate=2, blocks=2)


def command(engine, out, ranks=1, log="log.lammps", mpi=None, **params):
    """The scene deck's command line on an engine, with its log where asked ('none': no log);
    mpi: the words that start the ranks, when not the build's mpirun."""
    eng = engines.get(engine)
    cmd = eng.command(ranks, mpi) + ["-in", str(scene.DECK), "-log", log, "-nocite"]
    for k, v in {"inputs": str(scene.INPUTS), "out": str(out), **params}.items():
        cmd += ["-var", k, str(v)]
    return cmd


def start(engine, out, ranks=1, **params):
    """The scene running in the background (its own process group), its output in out/screen."""
    scene.needs(engine)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    return engines.start(command(engine, out, ranks, **params), out, out / "screen")


def summary_when(out, ready, proc, timeout=120):
    """summary.json as soon as ready(summary) holds (the run still going)."""
    end = time.time() + timeout
    while time.time() < end:
        assert proc.poll() is None, (Path(out) / "screen").read_text(errors="replace")[-2000:]
        try:
            s = json.loads((Path(out) / "summary.json").read_text())
            if ready(s):
                return s
        except (OSError, ValueError):
            pass
        time.sleep(0.05)
    raise AssertionError(f"the run in {out} did not get there in {timeout} s")


def finish(proc, timeout=120):
    """The exit status and output of a started run that is ending."""
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        engines.stop(proc)
        raise
    return proc.returncode


def error_line(text):
    return next((l for l in text.splitlines() if l.startswith("ERROR")), "")


def restart_is_whole(path, tmp_path, engine="launcher"):
    """LAMMPS itself (the engine's, which wrote it) reads the restart file back: its atoms."""
    deck = LOAD_STYLES + f'read_restart {path}\nprint "ATOMS $(count(all))"\n'
    res = engines.run_lammps(deck, tmp_path / "readback", engine=engine)
    assert res.returncode == 0, res.output[-1500:]
    return int(re.search(r"^ATOMS (\d+)", res.stdout, re.M).group(1))


# ---------------------------------------------------------------------------------------------
# signals


def signal_stop(engine, tmp_path, sig, ranks=1):
    out = tmp_path / "run"
    proc = start(engine, out, ranks, **LONG)
    summary_when(out, lambda s: s["blocks_done"] >= 2, proc)
    # as Slurm and engines.stop() do: to the whole process group (mpirun forwards it)
    os.killpg(proc.pid, sig)
    code = finish(proc)
    return out, code, (out / "screen").read_text(errors="replace")


@pytest.mark.parametrize("engine", hosts.MODES)
def test_sigterm_stops_the_run_at_a_step_with_its_files(engine, tmp_path):
    out, code, text = signal_stop(engine, tmp_path, signal.SIGTERM)
    assert code != 0
    s = scene.summary(out)
    assert s["status"] == "stopped" and s["finished"] is False and s["ended_by"] is None
    assert s["stop"]["tag"] == "signal"
    step = s["step"]
    assert f"stopped by SIGTERM at step {step}" in s["stop"]["message"]
    assert error_line(text).startswith("ERROR: [signal] fix flow/strata: stopped by SIGTERM")
    assert engines.classify(code, text).kind == "signal"
    # the series holds every finished cycle, the last restart file is the stop's step, and whole
    series = results.Summary.load(out).series()
    assert len(series["count"]) == s["cycles_done"] == step // s["steps_per_cycle"]
    restart = out / f"restart.{step}"
    assert f"last restart file: {restart}" in s["stop"]["message"]
    assert restart_is_whole(restart, tmp_path, engine) == s["grains"] + s["base_disks"]


@pytest.mark.parametrize(
    "sig", [signal.SIGINT, signal.SIGHUP, signal.SIGUSR1], ids=lambda s: s.name
)
def test_other_signals_stop_it_alike(sig, tmp_path):
    out, code, text = signal_stop("launcher", tmp_path, sig)
    s = scene.summary(out)
    assert code != 0 and s["status"] == "stopped" and s["stop"]["tag"] == "signal"
    assert f"stopped by {sig.name} at step {s['step']}" in s["stop"]["message"]


@pytest.mark.parametrize("engine", ["launcher", "plugin"])
def test_sigterm_on_two_ranks(engine, tmp_path):
    """mpirun forwards SIGTERM to both ranks: they stop at the same step, rank 0 writes."""
    out, code, text = signal_stop(engine, tmp_path, signal.SIGTERM, ranks=2)
    s = scene.summary(out)
    assert code != 0 and s["status"] == "stopped" and s["stop"]["tag"] == "signal", text[-2000:]
    assert "2 by 1 by 1" in text or "1 by 2 by 1" in text
    restart = out / f"restart.{s['step']}"
    assert restart_is_whole(restart, tmp_path, engine) == s["grains"] + s["base_disks"]


def test_a_resumed_run_goes_on_from_the_signal_s_restart(tmp_path):
    """The last restart file a signal leaves continues the run: same blocks, same series."""
    out, code, _ = signal_stop("launcher", tmp_path, signal.SIGTERM)
    first = scene.summary(out)
    restart = out / f"restart.{first['step']}"
    done = first["cycles_done"]
    # the same blocks of 10 cycles, one more than the signal's cycle began
    cycles = (done // 10 + 1) * 10
    v = dict(LONG, cycles=cycles, blocks=cycles // 10, resume="yes", restart_file=restart)
    scene.run_scene(tmp_path / "resumed", **v).check()
    again = scene.summary(tmp_path / "resumed")
    assert again["status"] == "finished" and again["resumed_from_run"] == first["run_id"]
    n = first["blocks_done"]
    assert again["overall"]["block_values"][:n] == first["overall"]["block_values"]
    mine = results.Summary.load(tmp_path / "resumed").series()
    theirs = results.Summary.load(out).series()
    assert (mine["sum_vx"][:done] == theirs["sum_vx"]).all()


# ---------------------------------------------------------------------------------------------
# a full disk, simulated by a file-size limit (SIGXFSZ ignored: a write past it fails)


def limited(limit):
    def setup():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return setup


# an MPI rank limited on its own: Open MPI starts its ranks with SIGXFSZ's default action (the
# first write past the limit would kill the rank) and mpirun's own files stay unlimited
LIMITED_RANK = (
    "import os, resource, signal, sys; n = int(sys.argv[1]); "
    "signal.signal(signal.SIGXFSZ, signal.SIG_IGN); "
    "resource.setrlimit(resource.RLIMIT_FSIZE, (n, n)); os.execv(sys.argv[2], sys.argv[2:])"
)


def run_limited(engine, out, limit, ranks=1, **params):
    """The scene with every file it writes limited to `limit` bytes; no log (LAMMPS's log would
    hit the limit first), the screen through a pipe (no limit)."""
    scene.needs(engine)
    out.mkdir(parents=True, exist_ok=True)
    env = engines.mpi_env()
    # Open MPI's shared-memory files would hit the limit too: the serial run needs none, ranks
    # talk through TCP
    env.update(
        OMPI_MCA_gds="hash", PMIX_MCA_gds="hash", OMPI_MCA_btl="self,tcp" if ranks > 1 else "self"
    )
    mpi = [engines.paths()["mpirun"], "-np", str(ranks), "/usr/bin/python3", "-c", LIMITED_RANK]
    proc = subprocess.run(
        command(engine, out, ranks, log="none", mpi=mpi + [str(limit)], **params),
        cwd=out,
        capture_output=True,
        text=True,
        errors="replace",
        env=env,
        preexec_fn=limited(limit) if ranks == 1 else None,
        stdin=subprocess.DEVNULL,
        timeout=600,
    )
    return proc.returncode, proc.stdout + proc.stderr


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("engine", hosts.MODES)
def test_a_base_data_file_cut_short_by_a_full_disk_is_an_io_error(engine, ranks, tmp_path):
    """The deck writes the base's disks into a data file with LAMMPS's print, which does not
    check its writes: a file cut short stops the deck before read_data, naming it, and goes."""
    out = tmp_path / "cut"
    code, text = run_limited(engine, out, 2000, ranks, **TINY)
    assert code != 0, text[-2000:]
    data = out / "base.data"
    line = error_line(text)
    assert line.startswith(
        f"ERROR: [io_error] check_variable: the file '{data}' is incomplete"
    ), text[-2000:]
    assert engines.classify(code, text).kind == "io_error"
    assert "Reading data file" not in text
    # written completely or not at all; nothing of the run yet
    assert not data.exists() and not (out / "summary.json").exists()


# a file the deck printed, cut short, between two run commands of one grain's measurement
BETWEEN_RUNS = decks.one_grain_deck(
    "fix flow grains flow/strata 10 0.0 1.0 2 equilibrate 0 cycles 4 blocks 1 summary s.json\n"
    "fix field grains flow/field 10 0.0 2.5 4 1.0 6 2 equilibrate 0 cycles 4 blocks 1 every 1 "
    "file f.json\n",
    end="print 'a' file cut.txt screen no\nvariable cut string cut.txt\n"
    "check_variable cut lines 3\nrun 20\n",
)


def test_an_io_error_between_run_commands_is_the_stop_the_files_report(tmp_path):
    """The first run command ends before the block ('incomplete', which the next one would
    resume); the io_error of a check between them stops the deck, and the summary and the field
    say so."""
    res = engines.run_lammps(BETWEEN_RUNS, tmp_path)
    assert res.ending.kind == "io_error", res.output[-1500:]
    for name in ("s.json", "f.json"):
        data = json.loads((tmp_path / name).read_text())
        assert data["status"] == "stopped" and data["step"] == 20, (name, data)
        assert data["stop"]["tag"] == "io_error", (name, data["stop"])
        assert "the file 'cut.txt' is incomplete" in data["stop"]["message"], (name, data)


@pytest.mark.parametrize("engine", hosts.MODES)
def test_a_restart_file_cut_short_by_a_full_disk_is_an_io_error(engine, tmp_path):
    """LAMMPS loses the last buffer of a restart file without a word when the disk is full (it
    checks for errors before its final flush): the run must not end as finished."""
    scene.run_scene(tmp_path / "whole", engine=engine, **TINY).check()
    final = tmp_path / "whole" / f"restart.{6 * 400}"
    code, text = run_limited(engine, tmp_path / "cut", final.stat().st_size - 1, **TINY)
    assert code != 0, text[-2000:]
    s = scene.summary(tmp_path / "cut")
    cut = tmp_path / "cut" / final.name
    assert s["status"] == "stopped" and s["stop"]["tag"] == "io_error", s["stop"]
    assert f"the restart file '{cut}' is incomplete" in s["stop"]["message"]
    assert error_line(text).startswith("ERROR: [io_error] fix flow/strata: the restart file")


@pytest.mark.parametrize("engine", hosts.MODES)
def test_a_restart_file_lammps_cannot_write_is_an_io_error(engine, tmp_path):
    """A limit far below a restart file's size: LAMMPS's own ERROR ('I/O error while writing
    restart') ends the process; the summary still says io_error, naming the file."""
    code, text = run_limited(engine, tmp_path / "cut", 30000, **TINY)
    assert code != 0, text[-2000:]
    s = scene.summary(tmp_path / "cut")
    assert s["status"] == "stopped" and s["stop"]["tag"] == "io_error", s["stop"]
    assert "restart.1600" in s["stop"]["message"]


def test_a_summary_that_cannot_be_written_is_an_io_error(tmp_path):
    """The summary is the first file the fix writes; a resumed run, which builds no scene (the
    deck's base data file would meet the limit first), has it fail."""
    scene.run_scene(tmp_path / "whole", restarts="all", **TINY).check()
    restart = tmp_path / "whole" / "restart.1600"
    code, text = run_limited(
        "launcher", tmp_path / "run", 3000, resume="yes", restart_file=restart, **TINY
    )
    line = error_line(text)
    assert code != 0 and line.startswith("ERROR: [io_error] fix flow/strata: cannot write"), text
    assert "summary.json': File too large" in line
    assert engines.classify(code, text).kind == "io_error"
    # written completely or not at all: no summary, no temporary file
    assert not (tmp_path / "run" / "summary.json").exists()
    assert not list((tmp_path / "run").glob("*.tmp*"))


# ---------------------------------------------------------------------------------------------
# one run per output directory, and a clean start


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("engine", hosts.MODES)
def test_a_second_run_into_a_held_directory_stops_busy_and_touches_nothing(engine, ranks, tmp_path):
    out = tmp_path / "run"
    first = start("launcher", out, **LONG)
    held = summary_when(out, lambda s: s["blocks_done"] >= 1, first)
    # (the first run's temporary files come and go as it writes its summary)
    before = {p.name for p in out.iterdir() if ".tmp" not in p.name}
    second = scene.run_scene(out, engine=engine, np=ranks, **TINY)
    assert second.returncode != 0
    line = error_line(second.output)
    host = socket.gethostname()
    assert (
        f"ERROR: [busy] fix flow/strata: another run (pid {first.pid} on host {host}) is "
        f"writing into {out}"
    ) in line, line
    assert second.ending.kind == "busy"
    # the first run's files are its own (the second one's log aside, which LAMMPS opens first)
    assert scene.summary(out)["run_id"] == held["run_id"]
    files = {p.name for p in out.iterdir() if ".tmp" not in p.name}
    assert files <= before | {"log.lammps"}, files - before
    # the lock goes with the process, however it ends
    first.kill()
    first.wait()
    s = scene.summary(out)
    assert s["status"] == "running" and s["process"]["pid"] == first.pid
    with pytest.raises(ProcessLookupError):
        os.kill(first.pid, 0)
    third = scene.run_scene(out, **TINY).check()
    assert f"a new run into {out}: removed what an earlier run left" in third.output
    assert scene.summary(out)["status"] == "finished"


@pytest.mark.parametrize("engine", hosts.MODES)
def test_a_new_run_into_a_used_directory_starts_clean(engine, tmp_path):
    """A new run that stops before its first block leaves nothing of the earlier run's looking
    like its own; the control file and other files stay."""
    scene.needs(engine)
    out = tmp_path / "run"
    out.mkdir()
    stale = ["strata.dat", "series.npy", "restart.400", "restart.800", "snapshot.dump"]
    stale += ["trajectory.dump", "summary.json.tmp123"]
    for name in stale:
        (out / name).write_text("earlier run\n")
    (out / "summary.json").write_text(json.dumps({"status": "finished", "run_id": "old"}))
    kept = {"control": "", "notes.txt": "mine\n", "restart_notes": "mine\n"}
    for name, text in kept.items():
        (out / name).write_text(text)
    # f = 2: [step_limit] at step 623, before the first block ends (step 900)
    v = dict(s=20, h=4, width=90, f=2.0, cycles=10, equilibrate=8, blocks=2)
    res = scene.run_scene(out, engine=engine, control=out / "control", **v)
    assert res.ending.kind == "step_limit", res.output[-2000:]
    s = scene.summary(out)
    assert s["status"] == "stopped" and s["blocks_done"] == 0 and s["run_id"] != "old"
    assert not any((out / n).exists() for n in stale if n != "series.npy")
    assert (out / "series.npy").read_bytes()[:6] == b"\x93NUMPY"
    for name, text in kept.items():
        assert (out / name).read_text() == text, name
    removed = re.search(r"removed what an earlier run left: (.*)", res.output).group(1)
    assert {Path(p).name for p in removed.split(", ")} == set(stale) | {"summary.json"}


# ---------------------------------------------------------------------------------------------
# what tells a live run from a dead one


def utc(text):
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", text), text
    return datetime.strptime(text, "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=timezone.utc)


def test_the_summary_names_its_process(tmp_path):
    before = datetime.now(timezone.utc).replace(microsecond=0)
    res = scene.run_scene(tmp_path, **TINY).check()
    p = scene.summary(tmp_path)["process"]
    assert p["host"] == socket.gethostname() and isinstance(p["pid"], int) and p["pid"] > 0
    assert before <= utc(p["started"]) <= utc(p["updated"]) <= datetime.now(timezone.utc)
    assert res.returncode == 0


HEARTBEAT_DECK = decks.one_grain_deck(
    "fix flow grains flow/strata 10 0.0 1.0 2 equilibrate 0 cycles 10000000 blocks 1 &\n"
    "    summary summary.json heartbeat 0.2\n",
    steps=100000000,
    end="",
)


def test_the_summary_is_refreshed_between_block_ends(tmp_path):
    """One block of 10^7 cycles (far longer than the test waits on any machine): without block
    ends the summary is rewritten every heartbeat (0.2 s here, 60 s by default) with the step
    reached."""
    (tmp_path / "in.deck").write_text(HEARTBEAT_DECK)
    proc = engines.start(
        engines.get("launcher").command() + ["-in", "in.deck", "-log", "none"],
        tmp_path,
        tmp_path / "screen",
    )
    steps = set()
    try:
        first = summary_when(tmp_path, lambda s: s["step"] > 0, proc)
        steps.add(first["step"])
        later = summary_when(tmp_path, lambda s: s["step"] > first["step"], proc)
        steps.add(later["step"])
    finally:
        engines.stop(proc)
    assert later["blocks_done"] == 0 and later["status"] == "running" and len(steps) == 2
    assert later["cycles_done"] == later["step"] // 10
