#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# Starts and stops a one-node Slurm cluster (munged, slurmctld, slurmd) on this machine, every
# file of it (configuration, key, sockets, state, spool, logs, pid files) in one directory, so
# that the sweep's Slurm path can be tested against the real scheduler.
#
#   tools/slurm-local.sh start DIR   writes DIR/slurm.conf, starts the daemons, waits until the
#                                    node is idle; prints 'export SLURM_CONF=DIR/slurm.conf'
#   tools/slurm-local.sh stop DIR    stops the daemons by the pids in DIR/*.pid (never by name)
#
# No cgroups, no accounting database, no systemd: proctrack/linuxproc and task/none. Ports are
# free ones picked at start, so a second instance or a site's Slurm do not clash. Needs root (the
# daemons run as root) and Debian's slurm-wlm and munge (tools/setup.sh installs them). Exit
# status: 0 started (or stopped), 1 a daemon did not come up (its log tail on stderr), 2 usage.
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
dir=$(mkdir -p "$2" && cd "$2" && pwd)
conf=$dir/slurm.conf

stop() {
  local name pid
  # slurmd first: it may still report to slurmctld; munged last (both use it).
  for name in slurmd slurmctld munged; do
    [ -f "$dir/$name.pid" ] || continue
    pid=$(cat "$dir/$name.pid")
    if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
      kill -TERM "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null || true
    fi
    rm -f "$dir/$name.pid"
  done
}

fail() {
  echo "slurm-local: $1" >&2
  [ -n "${2:-}" ] && [ -f "$2" ] && tail -n 20 "$2" >&2
  stop
  exit 1
}

case $action in
  stop) stop; exit 0 ;;
  start) ;;
  *) usage ;;
esac

[ "$(id -u)" -eq 0 ] || { echo "slurm-local: needs root (slurmd runs jobs as any user)" >&2; exit 1; }
for exe in munged munge slurmctld slurmd sinfo; do
  command -v "$exe" >/dev/null || { echo "slurm-local: $exe not found: apt-get install slurm-wlm munge (tools/setup.sh)" >&2; exit 1; }
done
for name in munged slurmctld slurmd; do
  if [ -f "$dir/$name.pid" ] && kill -0 "$(cat "$dir/$name.pid")" 2>/dev/null; then
    echo "slurm-local: $name already runs from $dir (stop it first)" >&2; exit 1
  fi
done

mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
chmod 700 "$dir/munge"
# A key of our own (munged refuses keys that others can read).
[ -f "$dir/munge/munge.key" ] || head -c 1024 /dev/urandom >"$dir/munge/munge.key"
chmod 400 "$dir/munge/munge.key"
socket=$dir/munge/munge.socket
munged --force --socket="$socket" --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/munge.seed" \
  2>>"$dir/munged.log" || fail "munged did not start" "$dir/munged.log"
munge --socket="$socket" -n | unmunge --socket="$socket" >/dev/null \
  || fail "munge does not authenticate through $socket" "$dir/munged.log"

host=$(hostname -s)
cpus=$(nproc)
mem=$(awk '/MemTotal/ {printf "%d", $2 / 1024 * 0.8}' /proc/meminfo)
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks:
    s.bind(("127.0.0.1", 0))
print(*[s.getsockname()[1] for s in socks])')

cat >"$conf" <<EOF
# One-node Slurm of tools/slurm-local.sh (test cluster; everything lives in $dir)
ClusterName=sawtooth-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=pmix
ReturnToService=2
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2
MinJobAge=600
KillWait=5
InactiveLimit=0
SlurmctldTimeout=30
SlurmdTimeout=60
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF

export SLURM_CONF=$conf
slurmctld -f "$conf" 2>>"$dir/slurmctld.log" || fail "slurmctld did not start" "$dir/slurmctld.log"
slurmd -f "$conf" 2>>"$dir/slurmd.log" || fail "slurmd did not start" "$dir/slurmd.log"
for _ in $(seq 120); do
  state=$(sinfo -h -N -n "$host" -o %t 2>/dev/null || true)
  case $state in
    idle|mix|alloc) echo "export SLURM_CONF=$conf"; exit 0 ;;
  esac
  sleep 0.5
done
fail "the node did not become idle within 60 s (sinfo: '${state:-no answer}')" "$dir/slurmd.log"
