# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""How the suite starts its runs: the scene (inputs/in.sawtooth or sawtooth-ref) or one of its
own decks (inputs/stability/), each in a fresh run directory."""

import shutil
import subprocess
import time
from pathlib import Path

from analysis import engines

ENGINES = ("launcher", "plugin", "reference")
INPUTS = engines.REPO / "inputs"
SCENE_DECK = INPUTS / "in.sawtooth"
DECKS = INPUTS / "stability"


def fresh(run_dir):
    """An empty run directory."""
    run_dir = Path(run_dir)
    if run_dir.exists():
        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True)
    return run_dir


def engine_available(engine):
    """(True, '') or (False, why)."""
    try:
        p = engines.paths()
    except FileNotFoundError as e:
        return False, str(e)
    if engine == "reference":
        exe = p.get("reference") or ""
        if not exe or not Path(exe).exists():
            return False, ("the reference kernel (sawtooth-ref) is not in this build "
                           f"({engines.build_dir()}): paths()['reference'] = {exe!r}")
        return True, ""
    if engine == "plugin" and not p.get("plugin_host"):
        return False, "no PLUGIN host configured in this build"
    exe = p.get("launcher") if engine == "launcher" else p.get("plugin_host")
    if not exe or not Path(exe).exists():
        return False, f"{engine} executable {exe!r} does not exist"
    return True, ""


def _timed(start, run):
    run.wall_time = time.time() - start
    return run


def run_kernel(params, run_dir, timeout):
    """sawtooth-ref with --NAME VALUE for every parameter, writing into run_dir."""
    start = time.time()
    cmd = engines.reference_command()
    for k, v in {**params, "out": str(run_dir)}.items():
        cmd += [f"--{k}", str(v)]
    try:
        proc = subprocess.run(cmd, cwd=run_dir, capture_output=True, text=True,
                              timeout=timeout, stdin=subprocess.DEVNULL)
        res = engines.Result(proc.returncode, proc.stdout, proc.stderr, run_dir)
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode(errors="replace") if isinstance(e.stdout, bytes) \
            else (e.stdout or "")
        res = engines.Result(-9, out, f"timeout after {timeout} s", run_dir)
    return _timed(start, res)


def run_deck(engine, deck, run_dir, variables, timeout):
    """A LAMMPS deck with -var inputs and the given variables, in run_dir."""
    start = time.time()
    variables = dict(variables, inputs=str(INPUTS))
    try:
        res = engines.run_lammps(deck, run_dir, variables=variables, mode=engine,
                                 timeout=timeout)
    except subprocess.TimeoutExpired:
        res = engines.Result(-9, "", f"timeout after {timeout} s", run_dir)
    return _timed(start, res)
