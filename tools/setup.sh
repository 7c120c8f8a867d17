#!/usr/bin/env bash
# Idempotent set-up for sawtooth on Debian bookworm: apt packages, the matching LAMMPS source,
# a PLUGIN-enabled LAMMPS host in a cache outside the repository, then configure and build.
# A second run only re-checks and rebuilds what changed (seconds).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cache=${SAWTOOTH_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/sawtooth}
build=${SAWTOOTH_BUILD:-$repo/build}
jobs=$(nproc)
say() { printf '[setup] %s\n' "$*"; }

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)

packages=(lammps liblammps-dev python3-lammps libopenmpi-dev openmpi-bin libeigen3-dev cmake g++
          make libgtest-dev python3-numpy python3-scipy python3-pytest python3-matplotlib
          python3-mpi4py dpkg-dev pkg-config slurm-wlm munge)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

# The LAMMPS source package needs a deb-src entry; take the archive address from the existing
# bookworm entry so that it mirrors whatever this machine already uses.
src_list=/etc/apt/sources.list.d/sawtooth-deb-src.sources
need_update=0
if [ ! -f "$src_list" ] && ! grep -rqsE '^(deb-src|Types:.*deb-src)' /etc/apt/sources.list /etc/apt/sources.list.d/; then
  uri=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
  [ -n "$uri" ] || uri=$(awk '$1=="deb" && $3 ~ /^bookworm$/ {print $2; exit}' /etc/apt/sources.list 2>/dev/null || true)
  [ -n "$uri" ] || { echo "setup: cannot find the Debian archive address in /etc/apt to add a deb-src entry" >&2; exit 1; }
  say "adding deb-src entry for bookworm main"
  printf 'Types: deb-src\nURIs: %s\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' "$uri" \
    | "${sudo_cmd[@]}" tee "$src_list" >/dev/null
  need_update=1
fi

if [ ${#missing[@]} -gt 0 ] || [ $need_update -eq 1 ]; then
  say "apt-get update"
  "${sudo_cmd[@]}" apt-get update -qq
fi
if [ ${#missing[@]} -gt 0 ]; then
  say "installing: ${missing[*]}"
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi

# The exact source of the installed lammps package (headers incl. fmt/, and the PLUGIN host).
lmp_version=$(dpkg-query -W -f='${source:Version}' liblammps-dev)
upstream=${lmp_version%-*}
upstream=${upstream#*:}
src_root=$cache/src
src_dir=$src_root/lammps-$upstream
if [ ! -f "$src_dir/src/lammpsplugin.h" ]; then
  say "fetching LAMMPS source package $lmp_version into $src_root"
  mkdir -p "$src_root"
  (cd "$src_root" && apt-get source -qq "lammps=$lmp_version" >/dev/null)
  [ -f "$src_dir/src/lammpsplugin.h" ] || { echo "setup: source unpacked, but $src_dir/src/lammpsplugin.h is missing" >&2; exit 1; }
fi

# PLUGIN host: the same source, shared libraries, PLUGIN + GRANULAR, MPI, exceptions.
host=$cache/plugin-host-$upstream
if [ ! -x "$host/bin/lmp" ] || [ ! -f "$host/.complete" ]; then
  say "building the PLUGIN-enabled LAMMPS host into $host (about 10 minutes the first time)"
  hb=$cache/plugin-host-build-$upstream
  cmake -S "$src_dir/cmake" -B "$hb" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$host" \
    -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=off -DLAMMPS_EXCEPTIONS=on \
    -DLAMMPS_INSTALL_RPATH=on -DPKG_PLUGIN=on -DPKG_GRANULAR=on -DLAMMPS_SIZES=smallbig \
    -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_GZIP=off >"$cache/plugin-host-configure.log" 2>&1 \
    || { tail -40 "$cache/plugin-host-configure.log" >&2; exit 1; }
  cmake --build "$hb" -j "$jobs" >"$cache/plugin-host-build.log" 2>&1 \
    || { tail -40 "$cache/plugin-host-build.log" >&2; exit 1; }
  cmake --install "$hb" >/dev/null
  touch "$host/.complete"
fi

say "configuring $build"
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLAMMPS_SOURCE_DIR="$src_dir" \
  -DSAWTOOTH_PLUGIN_HOST="$host" >"$cache/configure.log" 2>&1 || { cat "$cache/configure.log" >&2; exit 1; }
cmake --build "$build" -j "$jobs" 2>&1 | tail -n 3
say "done: build in $build, LAMMPS source $src_dir, PLUGIN host $host"
