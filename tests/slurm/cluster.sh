#!/usr/bin/env bash
# A single-node Slurm cluster of the test's own, in a folder of its own: munged with a fresh key and socket there,
# slurmctld and slurmd on free ports with a generated slurm.conf (SlurmUser=root, state and spool folders there, one
# node with this machine's CPUs). Nothing of the machine's own Slurm or munge set-up is read or touched: the clients
# find this cluster through SLURM_CONF, and slurm.conf names this munge socket.
#
# Source it, then: cluster_start DIR (exports SLURM_CONF), cluster_stop (stops exactly the daemons it started, by
# the process ids it recorded; safe to call twice, and from an EXIT trap).

cluster_pids=()
cluster_dir=

# A TCP port nobody listens on, from the kernel.
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}

cluster_log() {
  local f
  for f in "$cluster_dir"/log/*.log; do
    [ -f "$f" ] && { echo "--- $f (last lines)"; tail -n 20 "$f"; }
  done
}

# Waits up to $2 seconds for the command $1 to succeed.
wait_for() {
  local cmd=$1 limit=$2 t=0
  until eval "$cmd" >/dev/null 2>&1; do
    sleep 0.2
    t=$((t + 1))
    if [ "$t" -ge $((limit * 5)) ]; then
      echo "cluster: gave up after ${limit} s waiting for: $cmd" >&2
      cluster_log >&2
      return 1
    fi
  done
}

cluster_start() {
  cluster_dir=$1
  mkdir -p "$cluster_dir"/{munge,socket,state,spool,log,run}
  chmod 700 "$cluster_dir/munge"  # the key's folder: munged refuses a key others can read
  chmod 755 "$cluster_dir/socket"
  local sbin=/usr/sbin
  for d in munged slurmctld slurmd; do
    if [ ! -x "$sbin/$d" ]; then
      echo "cluster: $sbin/$d is missing (scripts/setup.sh installs munge and slurm-wlm)" >&2
      return 1
    fi
  done

  # slurmd (22.05) will not start without a cgroup file system, even with proctrack/linuxproc and task/none.
  if ! grep -q " /sys/fs/cgroup " /proc/mounts; then
    echo "cluster: no file system mounted on /sys/fs/cgroup, which slurmd needs (in a chroot: mount --rbind /sys)" >&2
    return 1
  fi

  # munge: a key of our own, its socket in our folder.
  head -c 1024 /dev/urandom >"$cluster_dir/munge/munge.key"
  chmod 400 "$cluster_dir/munge/munge.key"
  local socket=$cluster_dir/socket/munge.socket
  "$sbin/munged" --foreground --force --socket="$socket" --key-file="$cluster_dir/munge/munge.key" \
    --pid-file="$cluster_dir/run/munged.pid" --log-file="$cluster_dir/log/munged.log" \
    --seed-file="$cluster_dir/munge/munged.seed" >>"$cluster_dir/log/munged.out" 2>&1 &
  cluster_pids+=($!)
  wait_for "[ -S '$socket' ]" 20 || return 1

  local ctld_port slurmd_port cpus host
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
  cpus=$(nproc)
  host=$(hostname -s)
  cat >"$cluster_dir/slurm.conf" <<CONF
ClusterName=cmgatlas-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$cluster_dir/state
SlurmdSpoolDir=$cluster_dir/spool
SlurmctldPidFile=$cluster_dir/run/slurmctld.pid
SlurmdPidFile=$cluster_dir/run/slurmd.pid
SlurmctldLogFile=$cluster_dir/log/slurmctld.log
SlurmdLogFile=$cluster_dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SchedulerType=sched/backfill
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=2
MinJobAge=600
NodeName=cmgnode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=cmgnode Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$cluster_dir/slurm.conf
  "$sbin/slurmctld" -D -i -f "$SLURM_CONF" >>"$cluster_dir/log/slurmctld.out" 2>&1 &
  cluster_pids+=($!)
  "$sbin/slurmd" -D -N cmgnode -f "$SLURM_CONF" >>"$cluster_dir/log/slurmd.out" 2>&1 &
  cluster_pids+=($!)
  wait_for "sinfo -h -N -o '%T' | grep -qE '^(idle|mixed|allocated)'" 60 || return 1
}

cluster_stop() {
  local p
  for p in "${cluster_pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${cluster_pids[@]}"; do
    local t=0
    while kill -0 "$p" 2>/dev/null && [ "$t" -lt 50 ]; do sleep 0.1; t=$((t + 1)); done
    kill -9 "$p" 2>/dev/null || true
  done
  cluster_pids=()
}
