#!/usr/bin/env bash
# A single-node Slurm cluster for the sweep tests, in a scratch folder; nothing under /etc/slurm is
# written (the daemons and the clients read $SLURM_CONF).
#   slurm_cluster.sh start DIR   -> prints `export SLURM_CONF=DIR/slurm.conf` on success
#   slurm_cluster.sh stop DIR    stops the daemons it started (by pid, never by name)
# Needs root (slurmd runs jobs as their user) and Debian's slurm-wlm and munge
# (scripts/install-deps.sh). Fails loudly, with the daemons' logs, when the cluster cannot start.
set -euo pipefail

action=${1:?usage: slurm_cluster.sh start|stop DIR}
dir=${2:?usage: slurm_cluster.sh start|stop DIR}

fail() {
  echo "slurm_cluster: $*" >&2
  for log in "$dir"/slurmctld.log "$dir"/slurmd.log /var/log/munge/munged.log; do
    if [ -f "$log" ]; then echo "--- $log" >&2; tail -n 30 "$log" >&2; fi
  done
  exit 1
}

stop() {
  for pidfile in "$dir"/slurmd.pid "$dir"/slurmctld.pid "$dir"/munged.started.pid; do
    if [ -f "$pidfile" ]; then
      pid=$(cat "$pidfile")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      rm -f "$pidfile"
    fi
  done
}

start_munge() {
  # A munged already answering (started by the system or an earlier run) is used as it is.
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then return; fi
  if [ ! -s /etc/munge/munge.key ]; then
    mkdir -p /etc/munge
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  mkdir -p /run/munge /var/lib/munge /var/log/munge
  chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge
  chmod 0400 /etc/munge/munge.key
  chmod 0755 /run/munge
  su -s /bin/sh munge -c /usr/sbin/munged \
    || fail "munged did not start"
  pgrep -u munge -n -x munged > "$dir/munged.started.pid" || true
  for _ in $(seq 50); do
    if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then return; fi
    sleep 0.1
  done
  fail "munge does not answer (munge -n | unmunge)"
}

write_conf() {
  local host cpus mem port
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(( $(free -m | awk '/^Mem:/ {print $2}') * 9 / 10 ))
  # Ports of this cluster alone, so that a leftover daemon of an earlier run cannot answer.
  port=$(( 20000 + ($$ % 5000) * 2 ))
  cat > "$dir/slurm.conf" <<CONF
ClusterName=softplan-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmUser=root
SlurmdUser=root
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmdSpoolDir=$dir/spool
StateSaveLocation=$dir/state
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  for tool in munge unmunge slurmctld slurmd sinfo sbatch squeue; do
    command -v "$tool" >/dev/null || [ -x "/usr/sbin/$tool" ] \
      || fail "$tool not found (apt-get install slurm-wlm munge; scripts/install-deps.sh)"
  done
  [ "$(id -u)" -eq 0 ] || fail "needs root (slurmd runs each job as its user)"
  mkdir -p "$dir/spool" "$dir/state"
  start_munge
  write_conf
  export SLURM_CONF=$dir/slurm.conf
  /usr/sbin/slurmctld || fail "slurmctld did not start"
  /usr/sbin/slurmd || fail "slurmd did not start"
  for _ in $(seq 150); do
    if sinfo -h -o '%T' 2>/dev/null | grep -qx 'idle'; then
      echo "export SLURM_CONF=$dir/slurm.conf"
      return
    fi
    sleep 0.2
  done
  fail "the node never became idle: $(sinfo -h 2>&1 || true)"
}

case "$action" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: slurm_cluster.sh start|stop DIR" >&2; exit 2 ;;
esac
