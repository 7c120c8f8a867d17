"""Runs the simulation engines in subprocesses (Debian's LAMMPS exits the process on ERROR) and
locates them through the paths file CMake writes into the build directory."""

import json
import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
MODES = ("launcher", "plugin")


def build_dir() -> Path:
    return Path(os.environ.get("SAWTOOTH_BUILD", REPO / "build")).resolve()


def paths() -> dict:
    """Executables and files of the current build (written by CMake at configure time)."""
    f = build_dir() / "sawtooth_paths.json"
    if not f.exists():
        raise FileNotFoundError(f"{f} is missing: run tools/setup.sh (or set SAWTOOTH_BUILD)")
    return json.loads(f.read_text())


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
    elif mode == "plugin":
        if not p.get("plugin_host"):
            raise RuntimeError("no PLUGIN host configured (SAWTOOTH_PLUGIN_HOST)")
        cmd = [p["plugin_host"], "-var", "plugin", p["plugin"]]
    else:
        raise ValueError(f"mode must be one of {MODES}, not {mode!r}")
    if np > 1:
        cmd = [p.get("mpirun", "mpirun"), "-np", str(np), *extra_mpi, *cmd]
    return cmd


def run_lammps(deck, cwd, variables=None, mode="launcher", np=1, timeout=600, args=()) -> Result:
    """Runs a deck (a path, or the text of one) in cwd. Variables become -var NAME VALUE."""
    cwd = Path(cwd).resolve()
    cwd.mkdir(parents=True, exist_ok=True)
    if isinstance(deck, Path) or (isinstance(deck, str) and "\n" not in deck and Path(deck).exists()):
        deck_path = Path(deck).resolve()
    else:
        deck_path = cwd / "in.deck"
        deck_path.write_text(deck)
    cmd = lammps_command(mode, np) + ["-in", str(deck_path), "-log", "log.lammps", "-nocite"]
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
