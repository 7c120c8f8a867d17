# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Installs and runs as a user would, outside the repository: the full build's `cmake --install`
into a prefix that is then moved (relocatable), its deck (which the installed launcher runs from
any directory with no -var inputs, its outputs in ./runs/scene), plugin (both of its files) and
harness; and, as an unprivileged user, a plugin-only build against a copy of a LAMMPS host
(source headers, library, lmp), installed into a prefix in a temporary directory and run from
there."""

import json
import os
import pwd
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

from analysis import engines, results
from tests.support import commands

SCENE = [
    "-var",
    "s",
    "10",
    "-var",
    "h",
    "2",
    "-var",
    "width",
    "30",
    "-var",
    "cycles",
    "6",
    "-var",
    "equilibrate",
    "2",
    "-var",
    "blocks",
    "2",
]
USER = "sawtooth-nonroot"


def run(cmd, cwd, env=None, timeout=600):
    proc = commands.run(cmd, cwd=cwd, env=env, timeout=timeout)
    assert (
        proc.returncode == 0
    ), f"{cmd} failed ({proc.returncode}):\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}"
    return proc.stdout


def installed_scene(lmp, prefix, cwd, env=None):
    """The installed deck with the installed plugin, run in cwd by lmp (a command list); returns
    its summary.json."""
    libdirs = [
        d for d in ("lib", "lib64", "lib/x86_64-linux-gnu") if (prefix / d / "sawtooth").is_dir()
    ]
    assert libdirs, f"no lib*/sawtooth/ in {prefix}"
    share = prefix / "share" / "sawtooth" / "inputs"
    out = run(
        lmp
        + [
            "-in",
            share / "in.sawtooth",
            "-var",
            "inputs",
            share,
            "-var",
            "plugin",
            prefix / libdirs[0] / "sawtooth" / "sawtoothplugin.so",
            "-var",
            "out",
            cwd,
            *SCENE,
            "-nocite",
        ],
        cwd,
        env,
    )
    assert "Loading plugin: Levanon-Rapaport grain contact" in out, out[-1500:]
    assert (prefix / libdirs[0] / "sawtooth" / "sawtoothstyles.so").is_file()
    return results.Summary.load(cwd).data


def test_full_install_is_relocatable_and_runs_from_anywhere(tmp_path):
    staged, prefix, elsewhere = (
        tmp_path / "staged",
        tmp_path / "moved" / "prefix",
        tmp_path / "elsewhere",
    )
    run(["cmake", "--install", engines.build_dir(), "--prefix", staged], tmp_path)
    prefix.parent.mkdir()
    staged.rename(prefix)
    elsewhere.mkdir()
    version = engines.paths()["version"]
    assert f"sawtooth {version} (commit " in run(
        [prefix / "bin" / "lmp_sawtooth", "--version"], elsewhere
    )
    assert run([prefix / "bin" / "sawtooth-ref", "--version"], elsewhere).startswith(
        f"sawtooth-ref {version}"
    )
    # the installed deck and launcher, as typed: no -var inputs, outputs in ./runs/scene
    deck = prefix / "share" / "sawtooth" / "inputs" / "in.sawtooth"
    run([prefix / "bin" / "lmp_sawtooth", "-in", deck, *SCENE], elsewhere)
    assert sorted(p.name for p in elsewhere.iterdir()) == ["runs"]
    typed = results.Summary.load(elsewhere / "runs" / "scene").data
    assert typed["blocks_done"] == 2 and (elsewhere / "runs" / "scene" / "log.lammps").is_file()
    shutil.rmtree(elsewhere / "runs")
    # the installed plugin in the PLUGIN host of the system LAMMPS version, in plugin mode
    host = next(iter(engines.paths()["hosts"].values()))
    summary = installed_scene([host["lmp"]], prefix, elsewhere, engines.mpi_env())
    assert summary["blocks_done"] == 2 and summary["provenance"]["version"] == version
    # the installed harness finds the installed engines, with no build directory in sight
    env = {k: v for k, v in engines.mpi_env().items() if k != "SAWTOOTH_BUILD"}
    env["PYTHONPATH"] = str(prefix / "share" / "sawtooth")
    run(
        [
            "/usr/bin/python3",
            "-m",
            "analysis",
            "--prefix",
            prefix,
            "demo",
            "--cycles",
            "6",
            "--equilibrate",
            "2",
            "--blocks",
            "2",
            "--out",
            elsewhere / "demo",
        ],
        elsewhere,
        env,
    )
    located = run(
        [
            "/usr/bin/python3",
            "-c",
            "from analysis import engines; import json; print(json.dumps(engines.paths()))",
        ],
        elsewhere,
        env,
    )
    assert json.loads(located)["launcher"] == str(prefix / "bin" / "lmp_sawtooth")
    assert (elsewhere / "demo" / "summary.json").exists()


def configure_plugin_only(tmp_path, *options):
    proc = subprocess.run(
        [
            "cmake",
            "-S",
            Path(engines.paths()["source_dir"]) / "plugin",
            "-B",
            tmp_path / "build-plugin",
            *options,
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    return proc.returncode, proc.stdout + proc.stderr


def test_plugin_only_build_takes_sizes_and_mpi_from_the_lammps_build(tmp_path):
    host = list(engines.paths()["hosts"].values())[-1]
    rc, out = configure_plugin_only(tmp_path, f"-DLAMMPS_BUILD_DIR={host['build']}")
    assert rc == 0, out
    assert (
        f"sawtooth styles for LAMMPS {host['lammps_version']}" in out
        and "sizes smallbig, MPI ON" in out
    )


@pytest.mark.parametrize(
    "options,message",
    [
        (["-DLAMMPS_SIZES=bigbig"], "LAMMPS_SIZES=bigbig, but your LAMMPS in"),
        (
            ["-DLAMMPS_SOURCE_DIR=/nonexistent"],
            "LAMMPS_SOURCE_DIR=/nonexistent, but your LAMMPS in",
        ),
    ],
)
def test_plugin_only_build_refuses_settings_the_lammps_build_contradicts(
    tmp_path, options, message
):
    host = list(engines.paths()["hosts"].values())[-1]
    rc, out = configure_plugin_only(tmp_path, f"-DLAMMPS_BUILD_DIR={host['build']}", *options)
    assert rc != 0 and message in out, out[-2000:]


@pytest.mark.parametrize(
    "options,message",
    [
        ([], "Say which LAMMPS to build for"),
        (["-DLAMMPS_SOURCE_DIR=/tmp"], "'/tmp' is not a LAMMPS source tree"),
        (["-DLAMMPS_BUILD_DIR=/tmp"], "'/tmp' is not a LAMMPS CMake build directory"),
    ],
)
def test_plugin_only_build_says_what_is_missing(tmp_path, options, message):
    rc, out = configure_plugin_only(tmp_path, *options)
    assert rc != 0 and message in out, out[-2000:]


def copy_lammps(host_build: Path, dest: Path) -> dict:
    """What a user with their own LAMMPS has: its source headers, its installed lmp and library,
    and the integer sizes it was built with."""
    cache = dict(
        line.split("=", 1)
        for line in (host_build / "CMakeCache.txt").read_text().splitlines()
        if "=" in line and not line.startswith(("#", "//"))
    )
    source = Path(cache["CMAKE_HOME_DIRECTORY:INTERNAL"]).parent
    install = Path(cache["CMAKE_INSTALL_PREFIX:PATH"])
    headers = dest / "lammps-source" / "src"
    headers.mkdir(parents=True)
    for h in (source / "src").glob("*.h"):
        shutil.copy2(h, headers)
    for sub in ("fmt", "STUBS"):
        shutil.copytree(source / "src" / sub, headers / sub)
    shutil.copytree(install / "bin", dest / "lammps" / "bin", symlinks=True)
    shutil.copytree(
        install / cache["CMAKE_INSTALL_LIBDIR:PATH"], dest / "lammps" / "lib", symlinks=True
    )
    return {
        "source": headers.parent,
        "lmp": dest / "lammps" / "bin" / "lmp",
        "lib": dest / "lammps" / "lib",
        "sizes": cache["LAMMPS_SIZES:STRING"],
    }


def copy_sawtooth(dest: Path) -> Path:
    """A download of the sources the plugin-only build needs (no .git: commit 'unknown')."""
    for part in ("plugin", "cmake", "inputs"):
        shutil.copytree(engines.paths()["source_dir"] + "/" + part, dest / "sawtooth" / part)
    return dest / "sawtooth"


@pytest.fixture
def unprivileged_user():
    if os.geteuid() != 0:
        pytest.skip(
            "needs root to create an unprivileged user (useradd); as a normal user the "
            "README's 'Install' steps are the test"
        )
    created = subprocess.run(
        ["useradd", "--system", "--shell", "/bin/sh", "--no-create-home", USER],
        capture_output=True,
        text=True,
    )
    assert created.returncode in (0, 9), created.stderr  # 9: exists already
    yield pwd.getpwnam(USER)
    subprocess.run(["userdel", USER], capture_output=True)


def test_unprivileged_user_builds_installs_and_runs_plugin(unprivileged_user):
    host = list(engines.paths()["hosts"].values())[-1]  # the newest LAMMPS
    home = Path(tempfile.mkdtemp(prefix="sawtooth-user-", dir="/tmp"))
    try:
        lmp = copy_lammps(Path(host["build"]), home)
        src = copy_sawtooth(home)
        subprocess.run(
            ["chown", "-R", f"{unprivileged_user.pw_uid}:{unprivileged_user.pw_gid}", home],
            check=True,
        )
        as_user = [
            "runuser",
            "-u",
            USER,
            "--",
            "env",
            "-i",
            f"HOME={home}",
            "PATH=/usr/bin:/bin",
            f"LD_LIBRARY_PATH={lmp['lib']}",
        ]
        prefix = home / "prefix"
        run(
            as_user
            + [
                "cmake",
                "-S",
                src / "plugin",
                "-B",
                home / "build-plugin",
                f"-DLAMMPS_SOURCE_DIR={lmp['source']}",
                f"-DLAMMPS_SIZES={lmp['sizes']}",
                f"-DCMAKE_INSTALL_PREFIX={prefix}",
            ],
            home,
        )
        run(as_user + ["cmake", "--build", home / "build-plugin", "-j2"], home, timeout=900)
        run(as_user + ["cmake", "--install", home / "build-plugin"], home)
        work = home / "run"
        run(as_user + ["mkdir", work], home)
        summary = installed_scene(as_user + [lmp["lmp"]], prefix, work)
        assert summary["blocks_done"] == 2
        assert summary["provenance"]["lammps_version"] == host["lammps_version"]
        assert summary["provenance"]["commit"] == "unknown"
        assert all(p.stat().st_uid == unprivileged_user.pw_uid for p in prefix.rglob("*"))
    finally:
        shutil.rmtree(home, ignore_errors=True)


def test_setup_without_apt_names_what_is_missing(tmp_path):
    """tools/setup.sh --no-apt on a machine lacking a package: no apt, no sudo, a list instead."""
    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "dpkg-query").write_text(
        '#!/bin/sh\nfor a in "$@"; do [ "$a" = libgtest-dev ] && exit 1; done\n'
        'exec /usr/bin/dpkg-query "$@"\n'
    )
    (fake / "dpkg-query").chmod(0o755)
    for tool in ("apt-get", "sudo"):  # would leave a trace if called
        (fake / tool).write_text(f"#!/bin/sh\ntouch {tmp_path}/{tool}-called\nexit 1\n")
        (fake / tool).chmod(0o755)
    env = {
        **engines.mpi_env(),
        "PATH": f"{fake}:/usr/bin:/bin",
        "SAWTOOTH_CACHE": str(tmp_path / "cache"),
        "SAWTOOTH_BUILD": str(tmp_path / "build"),
    }
    proc = subprocess.run(
        ["bash", Path(engines.paths()["source_dir"]) / "tools" / "setup.sh", "--no-apt"],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 1
    assert "these Debian packages are missing: libgtest-dev" in proc.stderr, proc.stderr
    assert not list(tmp_path.glob("*-called")) and not (tmp_path / "build").exists()
