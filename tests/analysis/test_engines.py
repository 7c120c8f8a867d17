# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The engine layer (analysis/engines.py): every engine runs the same scene from the same names,
and classify tells how a run ended from the tag the engine printed, on real runs of every engine
forced to stop (overlap_limit, step_limit, lost_grains), refused (an ERROR without a tag), killed
and timed out; non_finite, which no short scene reaches before another check stops it, from the
message formats both engines print."""

import argparse
from pathlib import Path

import pytest

from analysis import __main__ as cli
from analysis import engines

ENGINES = ("launcher", "plugin", "plugin:2025", "reference")
TINY = dict(s=10, h=2, width=20, cycles=4, equilibrate=2, blocks=2)
# each forces one stop within a few steps (the first -var wins, so these come first)
FORCED = {
    "overlap_limit": dict(overlap_limit=0.99),  # resting contacts are closer than that
    "step_limit": dict(f=2.0, dt=0.02),  # impacts no step of 0.02 resolves
    "lost_grains": dict(dt=0.2, overlap_limit=0, step_limit=0),  # grains fly out of the box
}


def engine(name):
    eng = engines.get(name)
    if eng.missing():
        pytest.skip(eng.missing())
    return eng


@pytest.mark.parametrize("name", ENGINES)
def test_a_finished_scene_is_finished_and_leaves_its_summary(name, tmp_path):
    run = engine(name).run_scene(TINY, tmp_path)
    assert run.ending.ok and run.ending.kind == "finished" and run.returncode == 0
    s = run.check().summary()
    assert s.finished and s.status == "finished" and s.stop is None
    assert s.parameters["s"] == TINY["s"] and s.blocks_done == TINY["blocks"]
    assert run.wall_time > 0


@pytest.mark.parametrize("name", ENGINES)
@pytest.mark.parametrize("tag", sorted(FORCED))
def test_a_forced_stop_is_classified_by_its_tag(name, tag, tmp_path):
    run = engine(name).run_scene({**FORCED[tag], **TINY}, tmp_path)
    assert run.returncode > 0
    assert run.ending.kind == tag and not run.ending.ok, run.output[-1500:]
    assert f"[{tag}]" in run.ending.message and "ERROR" in run.ending.message
    assert "fix_flow_strata.cpp:" not in run.ending.message  # no source location
    s = run.summary()
    assert s is not None and not s.finished and s.stop["tag"] == tag
    with pytest.raises(RuntimeError, match=tag):
        run.check()


def test_a_stop_written_only_to_the_log_is_found_there(tmp_path):
    run = engine("launcher").run_scene({**FORCED["overlap_limit"], **TINY}, tmp_path, screen=False)
    assert "[overlap_limit]" not in run.stdout
    assert run.ending.kind == "overlap_limit"


@pytest.mark.parametrize("name", ENGINES)
def test_a_refused_value_is_an_error_not_a_stop(name, tmp_path):
    run = engine(name).run_scene({**TINY, "s": "abc"}, tmp_path)
    assert run.returncode > 0 and run.ending.kind == "error"
    assert run.summary() is None


def test_a_killed_and_a_timed_out_process(tmp_path):
    killed = engines.execute(["sh", "-c", "kill -9 $$"], tmp_path)
    assert killed.ending.kind == "killed" and "signal 9" in killed.ending.message
    slow = engine("launcher").run_scene({**TINY, "cycles": 100000}, tmp_path / "slow", timeout=2)
    assert slow.timed_out and slow.ending.kind == "timeout"


def test_every_process_has_its_own_mpi_session_directory_removed_after_it(tmp_path):
    # side by side, processes sharing Open MPI's session directory race on its top directory
    # (one fails in MPI_Init): each gets one of its own, gone once the process is
    show = 'test -d "$OMPI_MCA_orte_tmpdir_base" && echo "$OMPI_MCA_orte_tmpdir_base"'
    runs = [engines.execute(["sh", "-c", show], tmp_path) for _ in range(2)]
    dirs = [r.stdout.strip() for r in runs]
    assert all(r.returncode == 0 for r in runs) and len(set(dirs)) == 2
    procs = [engines.start(["sh", "-c", show], tmp_path, tmp_path / f"out{k}") for k in range(2)]
    for p in procs:
        p.wait()
    dirs += [(tmp_path / f"out{k}").read_text().strip() for k in range(2)]
    assert len(set(dirs)) == 4 and all(d for d in dirs)
    del p, procs
    assert not any(Path(d).exists() for d in dirs)


def test_a_users_own_mpi_session_directory_stands(monkeypatch):
    monkeypatch.setenv("OMPI_MCA_orte_tmpdir_base", "/scratch/mine")
    assert engines.mpi_env(["lmp"], "/tmp/x")["OMPI_MCA_orte_tmpdir_base"] == "/scratch/mine"


# the formats of the non_finite stops (plugin/fix_flow_strata.cpp, reference/src/integrator.cpp)
NON_FINITE = [
    "ERROR on proc 0: [non_finite] fix flow/strata: atom 7 has velocity vx = nan on step 12: the "
    "run is unstable (time step too large for these coefficients?) "
    "(/src/plugin/fix_flow_strata.cpp:256)",
    "ERROR: [non_finite] fix flow/strata: the flow of block 1 is inf: the run is unstable",
    "ERROR: [non_finite] sawtooth-ref: UNSTABLE, run aborted: step 3: grain 4 has a non-finite "
    "state: x = nan, y = 1, v = nan, 0, omega = 0, f = nan, 0",
]


@pytest.mark.parametrize("line", NON_FINITE)
def test_non_finite(line):
    ending = engines.classify(1, "some output\n" + line + "\nmore\n")
    assert ending.kind == "non_finite" and ending.message.startswith("ERROR")
    assert not ending.message.endswith(":256)")


@pytest.mark.parametrize("tag", ["signal", "io_error", "busy", "control"])
def test_the_ends_from_outside_are_classified_by_their_tags(tag):
    """A run ended from outside (a signal, a file it could not write, another run in its output
    directory, a bad control file) carries its own tag, as the physics' stops do."""
    line = f"ERROR: [{tag}] fix flow/strata: what happened (/src/plugin/fix_flow_strata.cpp:12)"
    ending = engines.classify(1, "some output\n" + line + "\nmore\n")
    assert ending.kind == tag and not ending.ok
    assert ending.message == f"ERROR: [{tag}] fix flow/strata: what happened"
    assert tag in engines.STOP_TAGS and tag in engines.KINDS


def test_only_the_tag_decides_never_the_wording():
    # prose that names a stop is not a stop; an unknown tag is an error; exit 0 is finished
    assert engines.classify(1, "ERROR: atoms closer than overlap_limit (lost, nan)").kind == "error"
    assert engines.classify(1, "ERROR: [no_such_tag] x").kind == "error"
    assert engines.classify(1, "WARNING: [step_limit] x\n").kind == "error"
    assert engines.classify(0, "step_limit overlap_limit").kind == "finished"
    assert (
        engines.classify(3, "ERROR: [lost_grains] a\nERROR: [non_finite] b").kind == "lost_grains"
    )
    assert engines.classify(1, "", signal=15).kind == "killed"
    assert engines.classify(None, "", timed_out=True).kind == "timeout"


# the stop tags of ENGINE_CONTRACT.md section 4 beyond the physical stops: a caught signal, a
# failed write, a second run into a busy directory, a bad control file
CONTRACT_STOPS = [
    ("signal", "ERROR: [signal] fix flow/strata: SIGTERM at step 1200: the run stops here"),
    ("io_error", "ERROR: [io_error] sawtooth-ref: cannot write out/series.npy: No space left"),
    ("busy", "ERROR: [busy] another run (pid 41 on host n1) is writing into out"),
    ("control", "ERROR on proc 0: [control] out/control holds 'halt', not 'stop'"),
    ("incomplete", "ERROR: [incomplete] the run ended after 1 of 2 blocks"),
]


@pytest.mark.parametrize("tag, line", CONTRACT_STOPS)
def test_the_contract_stop_tags_are_endings_of_their_own(tag, line):
    ending = engines.classify(1, "output\n" + line + "\n")
    assert ending.kind == tag and tag in engines.KINDS
    assert ending.message.startswith("ERROR")


def test_names():
    for name in ENGINES:
        eng = engines.get(name)
        assert eng.name == name and eng.is_lammps == (name != "reference")
        assert eng.family == name.split(":")[0]
    with pytest.raises(ValueError, match="launcher, plugin"):
        engines.get("lammps")
    with pytest.raises(ValueError, match="one core"):
        engines.get("reference").scene_command(TINY, "/tmp", ranks=2)


# every command that takes --engine, with the words before it (the command's required arguments)
COMMANDS = {
    "demo": ["demo"],
    "sweep": ["sweep", "--out", "x"],
    "reproduce": ["reproduce"],
    "figure": ["figure", "fig2"],
    "stability": ["stability"],
    "error_vs_runtime": ["error_vs_runtime"],
    "movie": ["movie"],
}


def command_line():
    ap = argparse.ArgumentParser(prog="python3 -m analysis")
    sub = ap.add_subparsers(dest="command", required=True)
    for module in cli.COMMANDS:
        module.add_parser(sub)
    return ap


@pytest.mark.parametrize("words", COMMANDS.values(), ids=COMMANDS)
def test_every_command_takes_the_same_engine_names(words, capsys):
    option = "--engines" if words[0] == "error_vs_runtime" else "--engine"
    args = command_line().parse_args([*words, option, "plugin:2025"])
    assert getattr(args, option[2:]) in ("plugin:2025", ["plugin:2025"])
    with pytest.raises(SystemExit) as e:
        command_line().parse_args([*words, option, "lammps"])
    assert e.value.code == 2
    assert "unknown engine 'lammps': one of launcher, plugin, plugin:<year>, reference" in (
        capsys.readouterr().err
    )


def test_the_movie_needs_a_lammps_engine(capsys):
    with pytest.raises(SystemExit):
        command_line().parse_args(["movie", "--engine", "reference"])
    assert "not a LAMMPS engine: one of launcher, plugin, plugin:<year>" in capsys.readouterr().err


def test_a_deck_runs_on_each_lammps_engine(tmp_path):
    for name in ENGINES[:3]:
        run = engine(name).run_deck(
            'print "x = $(v_a*2)"\n', tmp_path / name.replace(":", "_"), variables={"a": 21}
        )
        assert "x = 42" in run.check().output
