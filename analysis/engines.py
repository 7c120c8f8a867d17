# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Runs the simulation engines in subprocesses (Debian's LAMMPS exits the process on ERROR) and
locates them: in a build directory (the paths file CMake writes there), or in an install prefix
(share/sawtooth/sawtooth_paths.json, relative to the prefix). Where to look, first match wins:
SAWTOOTH_BUILD=DIR; SAWTOOTH_PREFIX=DIR (or `python3 -m analysis --prefix DIR`); the prefix this
harness is installed in; the repository's build/. Plugin mode in a prefix runs the PLUGIN-enabled
lmp named by SAWTOOTH_LMP (your own LAMMPS)."""

import json
import os
import re
import socket
import subprocess
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent    # the repository, or PREFIX/share/sawtooth
MODES = ("launcher", "plugin", "plugin:<year>")
PATHS_FILE = "sawtooth_paths.json"


def build_dir() -> Path:
    """Where the engines come from: the build directory, or the prefix's share/sawtooth."""
    if "SAWTOOTH_BUILD" not in os.environ:
        if os.environ.get("SAWTOOTH_PREFIX"):
            return Path(os.environ["SAWTOOTH_PREFIX"]).resolve() / "share" / "sawtooth"
        if (REPO / PATHS_FILE).exists():
            return REPO
    return Path(os.environ.get("SAWTOOTH_BUILD", REPO / "build")).resolve()


def paths() -> dict:
    """Executables and files of the current build or install (absolute paths)."""
    f = build_dir() / PATHS_FILE
    if not f.exists():
        raise FileNotFoundError(f"{f} is missing: run tools/setup.sh (or set SAWTOOTH_BUILD to a "
                                "build directory, or SAWTOOTH_PREFIX to an install prefix)")
    p = json.loads(f.read_text())
    if p.get("relative_to") == "prefix":
        prefix = (f.parent / p["prefix"]).resolve()
        p = {k: (str(prefix / v) if v and k in ("launcher", "plugin", "reference") else v)
             for k, v in p.items()}
        p["prefix"] = str(prefix)
        if os.environ.get("SAWTOOTH_LMP"):
            p["hosts"] = {"user": {"lmp": os.environ["SAWTOOTH_LMP"], "plugin": p["plugin"]}}
    return p


def mpi_env() -> dict:
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
    return env


@dataclass
class Result:
    returncode: int
    stdout: str
    stderr: str
    cwd: Path

    @property
    def output(self) -> str:
        return self.stdout + self.stderr

    def check(self) -> "Result":
        if self.returncode != 0:
            tail = "\n".join(self.output.splitlines()[-30:])
            raise RuntimeError(f"engine failed with exit code {self.returncode} in {self.cwd}:\n{tail}")
        return self


def lammps_command(mode: str = "launcher", np: int = 1, extra_mpi=()) -> list:
    """The command line prefix that starts LAMMPS with the sawtooth styles in the given mode."""
    p = paths()
    if mode == "launcher":
        cmd = [p["launcher"]]
    elif mode == "plugin" or mode.startswith("plugin:"):
        hosts = p.get("hosts") or {}
        if not hosts:
            raise RuntimeError("no PLUGIN host configured: tools/setup.sh sets SAWTOOTH_LAMMPS_HOSTS "
                               "in a build; for an install prefix, set SAWTOOTH_LMP to the lmp of a "
                               "LAMMPS with the PLUGIN package")
        tag = mode.partition(":")[2] or next(iter(hosts))
        if tag not in hosts:
            raise ValueError(f"mode {mode}: no PLUGIN host of {tag}; configured: {', '.join(hosts)}")
        cmd = [hosts[tag]["lmp"], "-var", "plugin", hosts[tag]["plugin"]]
    else:
        raise ValueError(f"mode must be one of {MODES}, not {mode!r}")
    if np > 1:
        cmd = [p.get("mpirun", "mpirun"), "-np", str(np), *extra_mpi, *cmd]
    return cmd


def run_lammps(deck, cwd, variables=None, mode="launcher", np=1, timeout=600, args=(),
               cite=False) -> Result:
    """Runs a deck (a path, or the text of one) in cwd. Variables become -var NAME VALUE.
    cite=True has LAMMPS write its citation reminder to log.cite."""
    cwd = Path(cwd).resolve()
    cwd.mkdir(parents=True, exist_ok=True)
    if isinstance(deck, Path) or (isinstance(deck, str) and "\n" not in deck and Path(deck).exists()):
        deck_path = Path(deck).resolve()
    else:
        deck_path = cwd / "in.deck"
        deck_path.write_text(deck)
    cmd = lammps_command(mode, np) + ["-in", str(deck_path), "-log", "log.lammps"]
    cmd += ["-cite", "log.cite"] if cite else ["-nocite"]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    cmd += list(args)
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                          env=mpi_env(), stdin=subprocess.DEVNULL)
    return Result(proc.returncode, proc.stdout, proc.stderr, cwd)


def reference_command() -> list:
    exe = paths().get("reference") or ""
    if not exe or not Path(exe).exists():
        raise RuntimeError("the reference kernel is not built (reference/; see README)")
    return [exe]


def run_reference(params: dict, out, timeout=24 * 3600, args=()) -> Result:
    """Runs sawtooth-ref with --NAME=VALUE for every parameter, writing into out."""
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    cmd = reference_command() + [f"--{k}={v}" for k, v in params.items()] + [f"--out={out}"]
    proc = subprocess.run(cmd + list(args), cwd=out, capture_output=True, text=True,
                          timeout=timeout, stdin=subprocess.DEVNULL)
    return Result(proc.returncode, proc.stdout, proc.stderr, out)


def provenance(engine: str = "launcher") -> dict:
    """What produced a result: sawtooth version, git commit (and dirty tree) of the engines' build,
    the LAMMPS version an engine runs on (None for the reference kernel), engine and host name.
    Asked from the built binaries themselves (--version), so it describes what actually runs."""
    p = paths()
    exe = p["reference"] if engine == "reference" else p["launcher"]
    line = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=60,
                          env=mpi_env(), stdin=subprocess.DEVNULL).stdout
    m = re.search(r"sawtooth(?:-ref)? (\S+) \(commit (\w+)(, with uncommitted changes)?\)"
                  r"(?:, LAMMPS (.+))?", line)
    if not m:
        raise RuntimeError(f"{exe} --version printed no version line: {line!r}")
    lammps_version = m.group(4)
    if engine.startswith("plugin"):
        hosts = p.get("hosts") or {}
        tag = engine.partition(":")[2] or next(iter(hosts), "")
        lammps_version = hosts.get(tag, {}).get("lammps_version")
    elif engine == "reference":
        lammps_version = None
    return {"version": m.group(1), "commit": m.group(2), "dirty": bool(m.group(3)),
            "lammps_version": lammps_version, "engine": engine, "host": socket.gethostname()}
