#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# Idempotent set-up for sawtooth on Debian bookworm: apt packages, the LAMMPS source matching the
# system liblammps, two PLUGIN-enabled LAMMPS hosts (that version, 29 Sep 2021, and 4 Feb 2025 from
# Debian trixie's source package) in a cache outside the repository, then configure and build.
# A second run only re-checks and rebuilds what changed (seconds).
#
#   tools/setup.sh [--no-apt] [--one-host]
#     --no-apt    (or SAWTOOTH_NO_APT=1) never call apt or sudo: for a user without root whose
#                 machine has the packages; says what is missing instead.
#     --one-host  (or SAWTOOTH_ONE_HOST=1) build only the host of the system LAMMPS version.
#   SAWTOOTH_CACHE (default ~/.cache/sawtooth), SAWTOOTH_BUILD (default build/) move them.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cache=${SAWTOOTH_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/sawtooth}
build=${SAWTOOTH_BUILD:-$repo/build}
no_apt=${SAWTOOTH_NO_APT:-0}
one_host=${SAWTOOTH_ONE_HOST:-0}
for arg in "$@"; do
  case $arg in
    --no-apt) no_apt=1 ;;
    --one-host) one_host=1 ;;
    *) echo "setup: unknown option '$arg' (allowed: --no-apt, --one-host)" >&2; exit 2 ;;
  esac
done
jobs=$(nproc)
say() { printf '[setup] %s\n' "$*"; }
die() { printf 'setup: %s\n' "$*" >&2; exit 1; }

# The second host: LAMMPS 4 Feb 2025, the source package of Debian trixie (source only).
second_suite=trixie
second_version=20250204+dfsg.1-2

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)

packages=(lammps liblammps-dev python3-lammps libopenmpi-dev openmpi-bin libeigen3-dev cmake g++
          make libgtest-dev python3-numpy python3-scipy python3-pytest python3-matplotlib
          python3-mpi4py dpkg-dev pkg-config git xz-utils slurm-wlm munge ffmpeg
          nlohmann-json3-dev clang-format black pyflakes3 python3-emcee)
# wanted, not needed: analysis/api.py returns a pandas DataFrame with it, plain rows without
optional=(python3-pandas)

not_installed() {
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || echo "$p"
  done
}
mapfile -t missing < <(not_installed "${packages[@]}")
mapfile -t missing_optional < <(not_installed "${optional[@]}")

if [ "$no_apt" = 1 ]; then
  [ ${#missing_optional[@]} -eq 0 ] || say "optional Debian packages not installed: ${missing_optional[*]}"
  if [ ${#missing[@]} -gt 0 ]; then
    die "without apt (--no-apt) these Debian packages are missing: ${missing[*]}
  Ask an administrator for: apt-get install ${missing[*]}
  Or build only the plugin against your own LAMMPS (docs/install.md, 'Use your own LAMMPS'):
  cmake -S plugin -B build-plugin -DLAMMPS_BUILD_DIR=<your LAMMPS build directory>"
  fi
elif [ $((${#missing[@]} + ${#missing_optional[@]})) -gt 0 ]; then
  missing+=("${missing_optional[@]}")
  say "installing: ${missing[*]}"
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi

lmp_version=$(dpkg-query -W -f='${source:Version}' liblammps-dev)
upstream=${lmp_version%-*}
upstream=${upstream#*:}

# Source packages need deb-src entries; take the archive address from the existing bookworm
# entry so that it mirrors whatever this machine already uses. The trixie entry is deb-src only:
# it lists source packages, never binaries, so no trixie binary can be installed through it.
# The stanza of source package lammps at one version, from apt's index (empty if unknown).
source_stanza() { apt-cache showsrc lammps 2>/dev/null | awk -v v="$1" 'BEGIN{RS=""} index($0 "\n", "\nVersion: " v "\n") {print; exit}'; }
known_source() { [ -n "$(source_stanza "$1")" ]; }
if [ "$no_apt" != 1 ]; then
  uri=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
  [ -n "$uri" ] || uri=$(awk '$1=="deb" && $3 ~ /^bookworm$/ {print $2; exit}' /etc/apt/sources.list 2>/dev/null || true)
  need_update=0
  add_src_entry() {    # version suite file
    known_source "$1" || [ -f "$3" ] && return 0
    [ -n "$uri" ] || die "cannot find the Debian archive address in /etc/apt to add a deb-src entry"
    say "adding a deb-src entry for $2 main ($3)"
    printf 'Types: deb-src\nURIs: %s\nSuites: %s\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' "$uri" "$2" \
      | "${sudo_cmd[@]}" tee "$3" >/dev/null
    need_update=1
  }
  add_src_entry "$lmp_version" bookworm /etc/apt/sources.list.d/sawtooth-deb-src.sources
  [ "$one_host" = 1 ] || add_src_entry "$second_version" $second_suite /etc/apt/sources.list.d/sawtooth-$second_suite-src.sources
  if [ $need_update -eq 1 ]; then
    say "apt-get update"
    "${sudo_cmd[@]}" apt-get update -qq
  fi
fi

src_root=$cache/src
mkdir -p "$src_root"
need_source() {    # what the user can do when a LAMMPS source cannot be fetched
  die "$1
  apt-get source needs a deb-src entry for $2 (tools/setup.sh adds it when allowed to use apt).
  Without it, unpack the LAMMPS source yourself into $src_root, or build only the plugin
  against your own LAMMPS (docs/install.md, 'Use your own LAMMPS')."
}

# The exact source of the installed lammps package (headers incl. fmt/, and the first host),
# with Debian's patches applied, as the system library was built.
src_dir=$src_root/lammps-$upstream
if [ ! -f "$src_dir/src/lammpsplugin.h" ]; then
  say "fetching LAMMPS source package $lmp_version into $src_root"
  (cd "$src_root" && apt-get source -qq "lammps=$lmp_version" >/dev/null) \
    || need_source "apt-get source lammps=$lmp_version failed" bookworm
  [ -f "$src_dir/src/lammpsplugin.h" ] || die "source unpacked, but $src_dir/src/lammpsplugin.h is missing"
fi

# The second host's upstream tarball. Debian's archive may answer 404 for the .dsc (then
# 'apt-get source' cannot unpack) while the tarballs download: so fetch with --download-only,
# check the tarball against the SHA256 apt's index lists, and unpack it ourselves.
fetch_orig() {    # debian-version -> prints the unpacked source directory
  local version=$1 up=${1%-*}
  local marker=$src_root/lammps-$up.srcdir dl=$src_root/download-$up
  if [ -f "$marker" ] && [ -f "$src_root/$(cat "$marker")/src/lammpsplugin.h" ]; then
    echo "$src_root/$(cat "$marker")"; return 0
  fi
  local orig=lammps_$up.orig.tar.xz
  mkdir -p "$dl"
  say "fetching the LAMMPS $up source tarball (Debian $second_suite) into $dl" >&2
  (cd "$dl" && apt-get source --download-only -qq "lammps=$version" >/dev/null 2>&1) || true
  [ -f "$dl/$orig" ] || need_source "apt-get source --download-only lammps=$version fetched no $orig" $second_suite
  local want
  want=$(source_stanza "$version" | awk -v f="$orig" '/^Checksums-Sha256:/{s=1; next} /^[^ ]/{s=0} s && $3==f {print $1; exit}')
  [ -n "$want" ] || die "apt-cache showsrc lammps lists no SHA256 for $orig of version $version"
  local got
  got=$(sha256sum "$dl/$orig" | cut -d' ' -f1)
  [ "$got" = "$want" ] || die "$dl/$orig has SHA256 $got, but Debian's index says $want: delete it and rerun"
  local top
  top=$( (tar tJf "$dl/$orig" || true) | head -n1 | cut -d/ -f1)
  tar xJf "$dl/$orig" -C "$src_root"
  [ -f "$src_root/$top/src/lammpsplugin.h" ] || die "$orig unpacked into $src_root/$top without src/lammpsplugin.h"
  echo "$top" > "$marker"
  echo "$src_root/$top"
}

# A PLUGIN host from a source tree: shared libraries, PLUGIN + GRANULAR, MPI, RPATH, exceptions
# where the version has the option (later versions always have them). Prints its build directory.
build_host() {    # source-dir name
  local src=$1 name=$2
  local host=$cache/plugin-host-$name hb=$cache/plugin-host-build-$name
  if [ ! -x "$host/bin/lmp" ] || [ ! -f "$host/.complete" ]; then
    say "building the PLUGIN-enabled LAMMPS host $name into $host (about 10 minutes the first time)" >&2
    local start=$SECONDS extra=()
    grep -q 'option(LAMMPS_EXCEPTIONS' "$src/cmake/CMakeLists.txt" && extra+=(-DLAMMPS_EXCEPTIONS=on)
    cmake -S "$src/cmake" -B "$hb" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$host" \
      -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=off "${extra[@]}" \
      -DLAMMPS_INSTALL_RPATH=on -DPKG_PLUGIN=on -DPKG_GRANULAR=on -DLAMMPS_SIZES=smallbig \
      -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_GZIP=off >"$cache/plugin-host-configure-$name.log" 2>&1 \
      || { tail -40 "$cache/plugin-host-configure-$name.log" >&2; exit 1; }
    cmake --build "$hb" -j "$jobs" >"$cache/plugin-host-build-$name.log" 2>&1 \
      || { tail -40 "$cache/plugin-host-build-$name.log" >&2; exit 1; }
    cmake --install "$hb" >/dev/null
    touch "$host/.complete"
    say "host $name built in $(( (SECONDS - start) / 60 )) min $(( (SECONDS - start) % 60 )) s" >&2
  fi
  echo "$hb"
}

hosts=$(build_host "$src_dir" "$upstream")
if [ "$one_host" != 1 ]; then
  second_src=$(fetch_orig "$second_version")
  hosts="$hosts;$(build_host "$second_src" "${second_version%-*}")"
fi

say "configuring $build"
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLAMMPS_SOURCE_DIR="$src_dir" \
  -DSAWTOOTH_LAMMPS_HOSTS="$hosts" >"$cache/configure.log" 2>&1 || { cat "$cache/configure.log" >&2; exit 1; }
cmake --build "$build" -j "$jobs" 2>&1 | tail -n 3
say "done: build in $build, LAMMPS source $src_dir, PLUGIN hosts ${hosts//;/ }"
