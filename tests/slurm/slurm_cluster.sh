#!/usr/bin/env bash
# A one-node Slurm cluster of our own for a test, started and stopped around one command:
#
#   bash tests/slurm/slurm_cluster.sh COMMAND [ARGS...]
#
# Writes everything (munge key and socket, slurm.conf, cgroup.conf, state, spool, pid files,
# logs) into a fresh temporary folder, on free ports, so it collides with no other Slurm or
# munge on the machine and with no other run of itself. Starts munged, slurmctld and slurmd,
# waits (bounded) for the node to be idle, runs COMMAND with SLURM_CONF pointing at the
# cluster (and MOTIONOPT_SLURM_DIR at the folder), then stops everything it started, by PID,
# even when COMMAND fails or the script is interrupted, and removes the folder. Installs
# nothing: the Debian packages slurm-wlm and munge come from .ci/install-deps.
#
# Exit status: COMMAND's, or 77 (ctest's SKIP_RETURN_CODE) with a message when not root, when
# the programs are missing, or when the daemons do not come up within MOTIONOPT_SLURM_WAIT
# seconds (default 60). MOTIONOPT_SLURM_KEEP=1 keeps the folder for a look afterwards.
set -uo pipefail

readonly kSkip=77
wait_bound=${MOTIONOPT_SLURM_WAIT:-60}

skip() {
  echo "SKIP: slurm fixture: $*" >&2
  exit "$kSkip"
}

[ $# -ge 1 ] || { echo "usage: $0 COMMAND [ARGS...]" >&2; exit 2; }
[ "$(id -u)" = 0 ] || skip "needs root (slurmd runs jobs as their user; SlurmUser=root)"
for program in munged munge unmunge slurmctld slurmd sbatch scontrol sinfo scancel; do
  command -v "$program" >/dev/null 2>&1 || [ -x "/usr/sbin/$program" ] ||
    skip "$program not found (bash .ci/install-deps installs slurm-wlm and munge)"
done
PATH=$PATH:/usr/sbin

dir=$(mktemp -d "${TMPDIR:-/tmp}/motionopt-slurm.XXXXXX") || skip "cannot make a folder"
chmod 755 "$dir"  # munged wants its socket's folders searchable by all
# Every daemon and every job carries this in its environment: how stop_all finds the
# processes this run started (slurmstepd and jobs are started by slurmd, not by us).
export MOTIONOPT_SLURM_FIXTURE=$dir

# PIDs of live processes whose environment holds our marker, except this shell.
marked_pids() {
  local environ pid
  for environ in /proc/[0-9]*/environ; do
    pid=${environ#/proc/}
    pid=${pid%/environ}
    [ "$pid" = $$ ] && continue
    if { tr '\0' '\n' <"$environ"; } 2>/dev/null | grep -qxF "MOTIONOPT_SLURM_FIXTURE=$dir"; then
      echo "$pid"
    fi
  done
}

# The PID in a pid file when that process is still alive (and not a zombie).
live_pid_from() {
  local pid
  pid=$(cat "$1" 2>/dev/null) || return 1
  [[ "$pid" =~ ^[0-9]+$ ]] && [ -d "/proc/$pid" ] &&
    ! grep -q '^State:[[:space:]]*Z' "/proc/$pid/status" 2>/dev/null && echo "$pid"
}

# TERM, then KILL after a bound, for each PID given.
stop_pids() {
  local pid waited=0 alive
  [ $# -gt 0 ] || return 0
  kill -TERM "$@" 2>/dev/null
  while :; do
    alive=()
    for pid in "$@"; do
      [ -d "/proc/$pid" ] && ! grep -q '^State:[[:space:]]*Z' "/proc/$pid/status" 2>/dev/null &&
        alive+=("$pid")
    done
    [ ${#alive[@]} -eq 0 ] && return 0
    if [ "$waited" -ge 100 ]; then  # 10 s
      kill -KILL "${alive[@]}" 2>/dev/null
      return 0
    fi
    sleep 0.1
    waited=$((waited + 1))
  done
}

stopped=0
stop_all() {
  [ "$stopped" = 1 ] && return
  stopped=1
  if [ -n "$(live_pid_from "$dir/slurmctld.pid")" ]; then
    SLURM_CONF=$dir/slurm.conf timeout 10 scancel --quiet --user=root 2>/dev/null
  fi
  local pids=()
  for daemon in slurmd slurmctld; do
    pid=$(live_pid_from "$dir/$daemon.pid") && pids+=("$pid")
  done
  stop_pids "${pids[@]}"
  # What slurmd started (slurmstepd, jobs) and anything else of ours still running.
  mapfile -t pids < <(marked_pids)
  stop_pids "${pids[@]}"
  pid=$(live_pid_from "$dir/munged.pid") && stop_pids "$pid"
  if [ "${MOTIONOPT_SLURM_KEEP:-0}" = 1 ]; then
    echo "slurm fixture: kept $dir" >&2
  else
    rm -rf "$dir"
  fi
}
trap stop_all EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

show_logs() {
  local log
  for log in munged.log slurmctld.log slurmd.log; do
    [ -f "$dir/$log" ] && { echo "--- $log (last lines)" >&2; tail -n 15 "$dir/$log" >&2; }
  done
}

# Two free TCP ports, chosen by the kernel.
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks: s.bind(("127.0.0.1", 0))
print(*[s.getsockname()[1] for s in socks])') || skip "cannot find free ports"

host=$(hostname -s)
cpus=$(nproc)
memory_mb=$(awk '/^MemTotal:/ { print int($2 / 1024 * 0.9) }' /proc/meminfo)
mkdir -p "$dir/munge" "$dir/state" "$dir/spool"

# munged: a key and a socket of our own, so a system munged (if any) is left alone.
head -c 1024 /dev/urandom >"$dir/munge/munge.key"
chmod 400 "$dir/munge/munge.key"
socket=$dir/munge/munge.socket
munged --force --socket="$socket" --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed" ||
  { show_logs; skip "munged did not start"; }

cat >"$dir/slurm.conf" <<EOF
# Written by tests/slurm/slurm_cluster.sh for one test run; removed after it.
ClusterName=motionopt-test
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
# No accounting database here: finished jobs stay visible to scontrol for MinJobAge seconds,
# and each job's end is also appended to a completion log.
MinJobAge=3600
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.log
ReturnToService=2
KillWait=5
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
NodeName=$host CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
# Slurm 22.05 refuses CgroupPlugin=disabled; v1 loads here and is not used by linuxproc.
echo "CgroupPlugin=cgroup/v1" >"$dir/cgroup.conf"
export SLURM_CONF=$dir/slurm.conf
export MOTIONOPT_SLURM_DIR=$dir

# Bounded waits: the machine may be loaded.
deadline=$((SECONDS + wait_bound))
until munge -S "$socket" -n 2>/dev/null | unmunge -S "$socket" >/dev/null 2>&1; do
  [ $SECONDS -lt $deadline ] || { show_logs; skip "munged not answering after ${wait_bound} s"; }
  sleep 0.2
done
slurmctld -f "$SLURM_CONF" || { show_logs; skip "slurmctld did not start"; }
slurmd -f "$SLURM_CONF" || { show_logs; skip "slurmd did not start"; }
until [ "$(sinfo --noheader --node="$host" --format=%T 2>/dev/null)" = idle ]; do
  [ $SECONDS -lt $deadline ] ||
    { show_logs; skip "node $host not idle after ${wait_bound} s ($(sinfo --noheader 2>&1))"; }
  sleep 0.5
done
echo "slurm fixture: node $host idle ($cpus CPUs) after $SECONDS s; SLURM_CONF=$SLURM_CONF" >&2

"$@"
status=$?
[ "$status" = 0 ] || show_logs
exit "$status"
