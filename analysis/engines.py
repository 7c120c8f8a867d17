# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The one module that runs an engine: the LAMMPS launcher, a LAMMPS PLUGIN host loading the
plugin, and the reference kernel, each in a subprocess (Debian's LAMMPS exits the process on
ERROR); and how a run ended, read from the `ERROR: [tag] ...` line both engines print.

Where the engines are, first match wins: SAWTOOTH_BUILD=DIR (a build directory: the paths file
CMake writes there); SAWTOOTH_PREFIX=DIR (or `python3 -m analysis --prefix DIR`: an install,
share/sawtooth/sawtooth_paths.json relative to the prefix); the prefix this harness is installed
in; the repository's build/. Plugin mode in a prefix runs the PLUGIN-enabled lmp named by
SAWTOOTH_LMP (your own LAMMPS)."""

import argparse
import ctypes
import json
import os
import re
import shutil
import signal as signals
import socket
import subprocess
import tempfile
import time
import weakref
from dataclasses import dataclass
from pathlib import Path

from analysis import results
from analysis.paths import INPUTS, REPO, SCENE_DECK

# the start of a deck built from the scene's pieces (inputs/*.lmp): styles, settings, parameters
DECK_HEAD = (
    f"variable inputs index {INPUTS}\n"
    "include ${inputs}/setup.lmp\ninclude ${inputs}/parameters.lmp\n"
)
PATHS_FILE = "sawtooth_paths.json"
NAMES = ("launcher", "plugin", "plugin:<year>", "reference")

# how a run can end: finished, a stop tag the engines print (ENGINE_CONTRACT.md section 4), or
# what the harness saw
STOP_TAGS = (
    "overlap_limit",
    "step_limit",
    "non_finite",
    "lost_grains",
    "incomplete",
    "signal",
    "io_error",
    "busy",
    "control",
)
KINDS = ("finished", *STOP_TAGS, "error", "killed", "timeout")


# ---------------------------------------------------------------------------------------------
# Where the engines are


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
        raise FileNotFoundError(
            f"{f} is missing: run tools/setup.sh (or set SAWTOOTH_BUILD to a "
            "build directory, or SAWTOOTH_PREFIX to an install prefix)"
        )
    p = json.loads(f.read_text())
    if p.get("relative_to") == "prefix":
        prefix = (f.parent / p["prefix"]).resolve()
        p = {
            k: (str(prefix / v) if v and k in ("launcher", "plugin", "reference") else v)
            for k, v in p.items()
        }
        p["prefix"] = str(prefix)
        if os.environ.get("SAWTOOTH_LMP"):
            p["hosts"] = {"user": {"lmp": os.environ["SAWTOOTH_LMP"], "plugin": p["plugin"]}}
    return p


# the words that start a program on several MPI ranks
MPI_LAUNCHERS = ("mpirun", "mpiexec", "orterun", "srun")


def mpi_env(cmd=None, session=None) -> dict:
    """The environment of an engine's process; for cmd, a command that starts one rank without an
    MPI launcher (an Open MPI singleton), also ess_singleton_isolated: no helper daemon (orted),
    which only MPI_Comm_spawn would use, is forked for it (about 0.1 s of CPU per process).
    session: a directory of the process's own for Open MPI's session files (orte_tmpdir_base).
    Processes that share one (/tmp by default) race on its top directory, which each removes at
    its end when it looks empty: one starting just then fails in MPI_Init ("A call to mkdir was
    unable to create the desired directory"), as replicas and tests started side by side on a
    busy machine do."""
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
    if session is not None:
        env.setdefault("OMPI_MCA_orte_tmpdir_base", str(session))
    if cmd and Path(str(cmd[0])).name not in MPI_LAUNCHERS:
        env.setdefault("OMPI_MCA_ess_singleton_isolated", "1")
    return env


def session_dir() -> str:
    """A new directory for one process's Open MPI session files (mpi_env), in the system's
    temporary directory (shared-memory files belong on a local disk, not beside the outputs)."""
    return tempfile.mkdtemp(prefix="sawtooth-mpi-")


# ---------------------------------------------------------------------------------------------
# How a run ended


@dataclass(frozen=True)
class Ending:
    """kind: one of KINDS; message: the engine's own words (its ERROR line without the source
    location), or what the harness saw (a signal, a timeout, the last line of output)."""

    kind: str
    message: str = ""

    @property
    def ok(self) -> bool:
        return self.kind == "finished"


_ERROR = re.compile(r"^ERROR(?: on proc \d+)?: (?:\[(\w+)\] )?(.*)$")
_LOCATION = re.compile(r"\s*\((?:/|src/)[^()]*:\d+\)\s*$")


def classify(returncode, output, timed_out=False, signal=None) -> Ending:
    """How a run ended, from its exit status and output: exit status 0 is "finished"; otherwise
    the tag of its first `ERROR: [tag]` line (any other ERROR line, or none, is "error"); a
    negative return code or a signal is "killed"; timed_out (the harness stopped it) "timeout"."""
    if timed_out:
        return Ending("timeout", "stopped by the harness: it ran longer than its time limit")
    if signal is None and returncode is not None and returncode < 0:
        signal = -returncode
    if signal is not None:
        return Ending("killed", f"killed by signal {signal}")
    if returncode == 0:
        return Ending("finished")
    said = error_ending(output)
    if said is not None:
        return said
    last = [l.strip() for l in output.splitlines() if l.strip()][-1:] or [""]
    return Ending(
        "error", f"exit status {returncode} without an ERROR line; last output: {last[0][:200]}"
    )


def error_ending(output) -> Ending:
    """The ending the first `ERROR: [tag] ...` line of the output says (a line without a known
    tag is "error"), or None when the output has no ERROR line."""
    for line in output.splitlines():
        m = _ERROR.match(line.strip())
        if m:
            message = _LOCATION.sub("", line.strip())
            return Ending(m.group(1) if m.group(1) in STOP_TAGS else "error", message)
    return None


@dataclass
class Run:
    """One finished engine process."""

    returncode: int
    stdout: str
    stderr: str
    cwd: Path
    wall_time: float = 0.0
    timed_out: bool = False

    @property
    def output(self) -> str:
        return self.stdout + self.stderr

    @property
    def ending(self) -> Ending:
        """classify() of this run; LAMMPS's own log is read too when the screen output has no
        ERROR line (-screen none, or an error written to the log only)."""
        text = self.output
        log = Path(self.cwd) / "log.lammps"
        if self.returncode != 0 and error_ending(text) is None and log.exists():
            text += "\n" + log.read_text(errors="replace")
        return classify(self.returncode, text, self.timed_out)

    def check(self) -> "Run":
        """Itself if the run finished; RuntimeError with the tail of its output otherwise."""
        ending = self.ending
        if not ending.ok:
            tail = "\n".join(self.output.splitlines()[-30:])
            raise RuntimeError(
                f"engine run in {self.cwd} ended {ending.kind} (exit status "
                f"{self.returncode}): {ending.message}\n{tail}"
            )
        return self

    def summary(self):
        """results.Summary of cwd/summary.json, or None when the run left none."""
        f = Path(self.cwd) / results.FILE
        return results.Summary.load(f) if f.exists() else None


# ---------------------------------------------------------------------------------------------
# Processes


def execute(cmd, cwd, timeout=None, env=None) -> Run:
    """Runs cmd in cwd, output captured, stdin closed; a run over `timeout` seconds is killed and
    comes back with timed_out set."""
    cwd = Path(cwd)
    start = time.time()
    session = session_dir()
    try:
        proc = subprocess.run(
            [str(c) for c in cmd],
            cwd=cwd,
            capture_output=True,
            text=True,
            timeout=timeout,
            env=env or mpi_env(cmd, session),
            stdin=subprocess.DEVNULL,
            errors="replace",
        )
        return Run(proc.returncode, proc.stdout, proc.stderr, cwd, time.time() - start)
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
        err = e.stderr.decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or "")
        return Run(
            -signals.SIGKILL,
            out,
            err + f"\ntimeout after {timeout} s",
            cwd,
            time.time() - start,
            timed_out=True,
        )
    finally:
        shutil.rmtree(session, ignore_errors=True)


try:
    _libc = ctypes.CDLL(None, use_errno=True)
except OSError:
    _libc = None


def _death_signal(parent):
    """preexec_fn of background engines: they die with the harness (prctl PR_SET_PDEATHSIG, kept
    across exec), even when it is SIGKILLed; and at once if it is already gone."""

    def setup():
        if _libc is not None:
            _libc.prctl(1, signals.SIGKILL, 0, 0, 0)
        if os.getppid() != parent:
            os._exit(1)

    return setup


def start(cmd, cwd: Path, output: Path) -> subprocess.Popen:
    """Starts cmd in the background, stdout and stderr into the file output, in its own process
    group (stop() ends mpirun and its ranks together) that dies with this process. Its Open MPI
    session directory (mpi_env) goes with the Popen object, or at this process's exit."""
    session = session_dir()
    with open(output, "wb") as out:
        try:
            proc = subprocess.Popen(
                [str(c) for c in cmd],
                cwd=cwd,
                stdout=out,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                env=mpi_env(cmd, session),
                start_new_session=True,
                preexec_fn=_death_signal(os.getpid()),
            )
        except OSError:
            shutil.rmtree(session, ignore_errors=True)
            raise
    weakref.finalize(proc, shutil.rmtree, session, True)
    return proc


def stop(proc, grace=5.0):
    """SIGTERM to a started process group (mpirun forwards it to its ranks), SIGKILL after grace."""
    if proc.poll() is not None:
        return
    for sig, wait in ((signals.SIGTERM, grace), (signals.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            pass
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


# ---------------------------------------------------------------------------------------------
# The engines


class Engine:
    """An engine by name; subclasses say how to start it and how to give it the scene."""

    name: str
    family: str  # launcher, plugin or reference: what the engine is, whatever its LAMMPS year
    is_lammps = True

    def missing(self) -> str:
        """Why this engine cannot run here ('' when it can)."""
        raise NotImplementedError

    def scene_command(self, params: dict, out, ranks=1, mpi=None, screen=True) -> list:
        """The argv of a scene run with the given deck variables into directory out, on ranks MPI
        ranks."""
        raise NotImplementedError

    def run_scene(
        self, params: dict, out, ranks=1, timeout=24 * 3600, extra=None, screen=True, args=()
    ) -> Run:
        """Runs the scene (inputs/in.sawtooth, or the kernel with the same names as options) into
        directory out; extra: further variables (after params); args: further command-line
        words."""
        out = Path(out).resolve()
        out.mkdir(parents=True, exist_ok=True)
        cmd = self.scene_command({**params, **(extra or {})}, out, ranks, screen=screen)
        return execute(cmd + list(args), out, timeout)

    def provenance(self) -> dict:
        """What produces this engine's results: sawtooth version, git commit (and dirty tree) of
        the build, the LAMMPS version it runs on (None for the kernel), engine and host name.
        Asked from the built binaries themselves (--version): it describes what actually runs."""
        p = paths()
        exe = p["reference"] if not self.is_lammps else p["launcher"]
        line = subprocess.run(
            [exe, "--version"],
            capture_output=True,
            text=True,
            timeout=60,
            env=mpi_env([exe]),
            stdin=subprocess.DEVNULL,
        ).stdout
        m = re.search(
            r"sawtooth(?:-ref)? (\S+) \(commit (\w+)(, with uncommitted changes)?\)"
            r"(?:, LAMMPS (.+))?",
            line,
        )
        if not m:
            raise RuntimeError(f"{exe} --version printed no version line: {line!r}")
        return {
            "version": m.group(1),
            "commit": m.group(2),
            "dirty": bool(m.group(3)),
            "lammps_version": self.lammps_version(m.group(4)),
            "engine": self.name,
            "host": socket.gethostname(),
        }

    def lammps_version(self, launcher_version):
        return launcher_version


class Lammps(Engine):
    """A LAMMPS engine: runs any deck, and the scene deck with -var NAME VALUE."""

    def program(self) -> list:
        """The words that start this LAMMPS with the sawtooth styles (one rank)."""
        raise NotImplementedError

    def command(self, ranks=1, mpi=None) -> list:
        """program(), on ranks MPI ranks through the build's mpirun, or after the words of mpi
        (srun inside a Slurm allocation) when given."""
        if ranks > 1 and mpi is not None:
            return [*mpi, *self.program()]
        if ranks > 1:
            return [paths().get("mpirun") or "mpirun", "-np", str(ranks), *self.program()]
        return self.program()

    def scene_command(self, params, out, ranks=1, mpi=None, screen=True):
        """-var inputs and out first, then the deck variables (params)."""
        cmd = self.command(ranks, mpi) + ["-in", str(SCENE_DECK), "-log", "log.lammps"]
        cmd += [] if screen else ["-screen", "none"]
        cmd.append("-nocite")
        defaults = {"inputs": str(INPUTS), "out": str(out)}
        for k, v in {**defaults, **params}.items():
            cmd += ["-var", k, str(v)]
        return cmd

    def run_deck(self, deck, cwd, variables=None, ranks=1, timeout=600, args=(), cite=False) -> Run:
        """Runs a deck (a path, or the text of one, written to cwd/in.deck) in cwd with -var NAME
        VALUE for each variable. cite=True has LAMMPS write its citation reminder to log.cite."""
        cwd = Path(cwd).resolve()
        cwd.mkdir(parents=True, exist_ok=True)
        if isinstance(deck, Path) or ("\n" not in deck and Path(deck).exists()):
            deck_path = Path(deck).resolve()
        else:
            deck_path = cwd / "in.deck"
            deck_path.write_text(deck)
        cmd = self.command(ranks) + ["-in", str(deck_path), "-log", "log.lammps"]
        cmd += ["-cite", "log.cite"] if cite else ["-nocite"]
        for k, v in (variables or {}).items():
            cmd += ["-var", k, str(v)]
        return execute(cmd + list(args), cwd, timeout)


class Launcher(Lammps):
    """lmp_sawtooth: Debian's liblammps with the styles built in; exe: another build of it (a
    benchmark's baseline, the test's build without the dispatch), by its path."""

    family = "launcher"

    def __init__(self, exe=None):
        self.name = "launcher"
        self.exe = str(exe) if exe else None

    def program(self):
        return [self.exe or paths()["launcher"]]

    def missing(self):
        exe = self.exe or paths().get("launcher") or ""
        return (
            ""
            if exe and Path(exe).is_file()
            else f"engine launcher: launcher is not built ({exe!r} in {build_dir()})"
        )


class PluginHost(Lammps):
    """A PLUGIN-enabled LAMMPS that loads sawtoothplugin.so (-var plugin FILE): the build's host of
    a given LAMMPS year (plugin:2021, plugin:2025), the first one for plain `plugin`, or in an
    install prefix the lmp named by SAWTOOTH_LMP."""

    family = "plugin"

    def __init__(self, year=None):
        self.name = f"plugin:{year}" if year else "plugin"
        self.year = year

    def host(self) -> dict:
        hosts = paths().get("hosts") or {}
        if not hosts:
            raise RuntimeError(
                "no PLUGIN host configured: tools/setup.sh sets "
                "SAWTOOTH_LAMMPS_HOSTS in a build; for an install prefix, set "
                "SAWTOOTH_LMP to the lmp of a LAMMPS with the PLUGIN package"
            )
        tag = self.year or next(iter(hosts))
        if tag not in hosts:
            raise ValueError(
                f"engine {self.name}: no PLUGIN host of {tag}; configured: {', '.join(hosts)}"
            )
        return hosts[tag]

    def program(self):
        host = self.host()
        return [host["lmp"], "-var", "plugin", host["plugin"]]

    def missing(self):
        try:
            host = self.host()
        except (RuntimeError, ValueError) as e:
            return str(e)
        if not Path(host["lmp"]).is_file():
            return f"engine {self.name}: the PLUGIN host {host['lmp']!r} is not built"
        if not Path(host["plugin"]).is_file():
            return f"engine {self.name}: the plugin {host['plugin']!r} is not built"
        return ""

    def lammps_version(self, launcher_version):
        try:
            return self.host().get("lammps_version")
        except (RuntimeError, ValueError):
            return None


class Kernel(Engine):
    """sawtooth-ref, the independent kernel: the scene's deck variables are its options."""

    family = "reference"
    is_lammps = False

    def __init__(self):
        self.name = "reference"

    def executable(self) -> str:
        exe = paths().get("reference") or ""
        if not exe or not Path(exe).is_file():
            raise RuntimeError(self.missing())
        return exe

    def missing(self):
        exe = paths().get("reference") or ""
        return (
            ""
            if exe and Path(exe).is_file()
            else (
                f"reference kernel not built (engines.paths()['reference'] is {exe!r} in "
                f"{build_dir()})"
            )
        )

    def options(self) -> set:
        """The option names sawtooth-ref --help lists."""
        usage = subprocess.run(
            [self.executable(), "--help"],
            capture_output=True,
            text=True,
            timeout=30,
            stdin=subprocess.DEVNULL,
        ).stdout
        return set(re.findall(r"^\s*--(\w+)", usage, re.M))

    def scene_command(self, params, out, ranks=1, mpi=None, screen=True):
        if ranks != 1:
            raise ValueError("the reference kernel runs on one core (one rank)")
        cmd = [self.executable()]
        for k, v in params.items():
            cmd += [f"--{k}", str(v)]
        return cmd + ["--out", str(out)]

    def run(self, args, cwd, timeout=3600) -> Run:
        """sawtooth-ref with any options (e.g. --from_data, --dump_forces) in cwd."""
        return execute([self.executable(), *args], cwd, timeout)

    def lammps_version(self, launcher_version):
        return None


def get(name: str) -> Engine:
    """The engine of a name: launcher, plugin (the first PLUGIN host), plugin:YEAR, reference."""
    if name == "launcher":
        return Launcher()
    if name == "reference":
        return Kernel()
    if name == "plugin":
        return PluginHost()
    if name.startswith("plugin:") and name[len("plugin:") :]:
        return PluginHost(name[len("plugin:") :])
    raise ValueError(f"unknown engine {name!r}: one of {', '.join(NAMES)}")


def argument(name: str) -> str:
    """argparse type= of every command's --engine: the name itself if get() knows it, else
    argparse's usage error naming the engines there are."""
    try:
        get(name)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e))
    return name


def lammps_argument(name: str) -> str:
    """argument() for the commands that need LAMMPS (dumps, decks): the kernel is refused."""
    if not get(argument(name)).is_lammps:
        lammps = [n for n in NAMES if n != "reference"]
        raise argparse.ArgumentTypeError(
            f"engine {name!r} is not a LAMMPS engine: one of {', '.join(lammps)}"
        )
    return name


def run_lammps(deck, cwd, variables=None, engine="launcher", **kw) -> Run:
    """get(engine).run_deck(...): the short form the deck tests use."""
    return get(engine).run_deck(deck, cwd, variables, **kw)
