#!/usr/bin/env bash
# A single-node Slurm cluster for tests, from Debian's slurm-wlm and munge (no systemd, no
# cgroups, no accounting): a private munged, slurmctld and slurmd, started in the background
# and stopped by their recorded PIDs.
#
#   scripts/slurm-cluster.sh start     # prints `export SLURM_CONF=…` for the clients
#   scripts/slurm-cluster.sh stop
#
# State (keys, sockets, spool, logs, PIDs) lives in $RHEODYN_SLURM_DIR (default
# /tmp/rheodyn-slurm). Ports 16817/16818 (not the defaults) so a system install is not
# disturbed. Every failure is loud: a non-zero exit with the daemon logs.
set -euo pipefail

dir="${RHEODYN_SLURM_DIR:-/tmp/rheodyn-slurm}"
conf="$dir/slurm.conf"
host="$(hostname -s)"
export SLURM_CONF="$conf"

die() {
  echo "slurm-cluster: $*" >&2
  for l in "$dir"/log/*.log; do
    [ -f "$l" ] && { echo "--- $l" >&2; tail -n 30 "$l" >&2; }
  done
  exit 1
}

# a stopped process may linger as a zombie until PID 1 reaps it: that counts as stopped
running() {
  local st
  st="$(ps -o stat= -p "$1" 2>/dev/null | tr -d ' ')" || return 1
  [ -n "$st" ] && [ "${st#Z}" = "$st" ]
}

stop_pid() { # name pidfile
  local f="$dir/$2" pid
  [ -f "$f" ] || return 0
  pid="$(cat "$f")"
  if running "$pid"; then
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 1 100); do running "$pid" || break; sleep 0.1; done
    if running "$pid"; then
      echo "slurm-cluster: $1 ($pid) did not stop on SIGTERM; SIGKILL" >&2
      kill -KILL "$pid" 2>/dev/null || true
    fi
  fi
  rm -f "$f"
}

start() {
  for b in munged slurmctld slurmd sbatch sinfo squeue scancel; do
    command -v "$b" >/dev/null || die "$b not found: apt-get install --no-install-recommends slurm-wlm munge"
  done
  if [ -f "$dir/slurmctld.pid" ] && running "$(cat "$dir/slurmctld.pid")"; then
    die "a cluster is already running in $dir (scripts/slurm-cluster.sh stop)"
  fi
  rm -rf "$dir"
  mkdir -p "$dir/munge" "$dir/spool/ctld" "$dir/spool/d" "$dir/log"
  chmod 700 "$dir/munge"
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munged.pid" --seed-file="$dir/munge/munged.seed" \
    --log-file="$dir/log/munged.log" --force || die "munged did not start"
  for _ in $(seq 1 50); do [ -S "$dir/munge/munge.socket" ] && break; sleep 0.1; done
  [ -S "$dir/munge/munge.socket" ] || die "munged socket did not appear"

  local cpus mem
  cpus="$(nproc)"
  mem=$((cpus * 512))
  cat >"$conf" <<CONF
ClusterName=rheodyn-test
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/spool/ctld
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MailProg=/bin/true
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
DefMemPerCPU=256
MinJobAge=4
ReturnToService=2
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -D -f "$conf" >>"$dir/log/slurmctld.out" 2>&1 &
  echo $! >"$dir/slurmctld.pid.bg"
  slurmd -D -N "$host" -f "$conf" >>"$dir/log/slurmd.out" 2>&1 &
  echo $! >"$dir/slurmd.pid.bg"
  local state=""
  for _ in $(seq 1 300); do
    state="$(sinfo -h -N -o %T 2>/dev/null | head -n1 || true)"
    [ "$state" = "idle" ] && break
    running "$(cat "$dir/slurmctld.pid.bg")" || die "slurmctld exited"
    running "$(cat "$dir/slurmd.pid.bg")" || die "slurmd exited"
    sleep 0.1
  done
  [ "$state" = "idle" ] || die "the node is not idle after 30 s (state: '${state:-none}')"
  echo "slurm-cluster: node $host idle ($cpus CPUs) in $dir" >&2
  echo "export SLURM_CONF=$conf"
}

stop() {
  if [ -f "$conf" ] && [ -f "$dir/slurmctld.pid.bg" ] && running "$(cat "$dir/slurmctld.pid.bg")"; then
    # cancel every job and wait for an empty queue, or slurmstepd outlives slurmd
    local jobs
    jobs="$(squeue -h -o %i 2>/dev/null || true)"
    [ -n "$jobs" ] && scancel --full $jobs 2>/dev/null || true
    for _ in $(seq 1 300); do
      [ -z "$(squeue -h -o %i 2>/dev/null || true)" ] && break
      sleep 0.1
    done
  fi
  # the background PIDs are the daemons themselves (-D: no fork)
  stop_pid slurmd slurmd.pid.bg
  stop_pid slurmctld slurmctld.pid.bg
  stop_pid munged munged.pid
  rm -f "$dir/slurmd.pid" "$dir/slurmctld.pid"
  echo "slurm-cluster: stopped" >&2
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop" >&2; exit 2 ;;
esac
