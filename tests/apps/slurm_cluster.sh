#!/usr/bin/env bash
# A one-node Slurm cluster on localhost for the tests: munged, slurmctld and slurmd with a
# minimal configuration, all state under DIR.
#   slurm_cluster.sh start DIR   starts them; prints SLURM_CONF=<DIR>/slurm.conf when ready
#   slurm_cluster.sh stop DIR    stops the daemons it started (by their pid files)
# Needs root and Debian's slurm-wlm and munge. Exits 2 when the daemons cannot start.
set -euo pipefail
action=$1
dir=$2

stop() {
  for daemon in slurmd slurmctld munged; do
    if [[ -f "$dir/$daemon.pid" ]]; then
      kill "$(cat "$dir/$daemon.pid")" 2>/dev/null || true
    fi
  done
  # Wait (bounded) for them to go, so the next cluster can take the ports.
  for _ in $(seq 50); do
    alive=0
    for daemon in slurmd slurmctld munged; do
      [[ -f "$dir/$daemon.pid" ]] && kill -0 "$(cat "$dir/$daemon.pid")" 2>/dev/null && alive=1
    done
    ((alive)) || break
    sleep 0.1
  done
}

fail() {
  echo "slurm_cluster: $*" >&2
  for log in "$dir"/*.log; do [[ -f $log ]] && { echo "--- $log"; tail -20 "$log"; } >&2; done
  stop
  exit 2
}

if [[ $action == stop ]]; then
  stop
  exit 0
fi

for tool in munged mungekey slurmctld slurmd sbatch; do
  command -v "$tool" >/dev/null || [[ -x /usr/sbin/$tool ]] || fail "$tool is not installed"
done
[[ $(id -u) -eq 0 ]] || fail "needs root (slurmd runs jobs as their users)"
mkdir -p "$dir"/{munge,spool,state}
chmod 700 "$dir/munge"

# munged: its own key and socket, so that it does not meet a munged of the machine.
/usr/sbin/mungekey --create --keyfile="$dir/munge/munge.key" --force
chmod 600 "$dir/munge/munge.key"
/usr/sbin/munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed" \
  --force || fail "munged did not start"

# Tasks and steps are bound to cores (task/affinity), as on most clusters, so a step that gets
# fewer CPUs than its task shows it in its affinity mask. A requeued job may start again
# cred_expire + about 15 s after it stopped (Slurm's default cred_expire is 120 s).
# Ports not Slurm's defaults, chosen from the directory name, to not meet another cluster.
port=$((20000 + $(cksum <<<"$dir" | cut -d' ' -f1) % 20000))
host=$(hostname -s)
cat >"$dir/slurm.conf" <<CONF
ClusterName=depthhintstest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket,cred_expire=10
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
TaskPluginParam=Cores
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
/usr/sbin/slurmctld -f "$SLURM_CONF" -i || fail "slurmctld did not start"
/usr/sbin/slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 100); do
  if sinfo -h -o %t 2>/dev/null | grep -Eq '^(idle|mix|alloc)'; then
    echo "SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.2
done
fail "the node did not come up: $(sinfo 2>&1 | tr '\n' ' ')"
