#!/bin/bash
# A real Slurm run: starts munged, slurmctld and slurmd for this host under WORK_DIR, submits the
# array script `swarmsim sweep --slurm` writes for a tiny sweep, waits for it, collects, and
# compares the table and digests with a one-process run. Exit 77 (ctest SKIP) only where the
# daemons cannot start.
# usage: slurm_test.sh SWARMSIM SOURCE_DIR WORK_DIR
set -euo pipefail
swarmsim=$1 src=$2 work=$3
skip() { echo "SKIP: $*"; exit 77; }
for tool in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null || skip "$tool not installed (Debian slurm-wlm and munge, scripts/install-deps.sh)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd needs root (SlurmUser=root)"

rm -rf "$work" && mkdir -p "$work"/{state,spool,munge} && chmod 700 "$work/munge"
host=$(hostname -s)
cpus=$(nproc)
port=$((17000 + $$ % 2000))  # away from a real cluster's 6817/6818
stop() {
  for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    [ -s "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
}
trap stop EXIT
dump_logs() { for f in "$work"/*.log "$work"/munge/*.log; do [ -f "$f" ] && { echo "== $f"; tail -20 "$f"; }; done; }

# munge with a fresh key (the key is an authentication secret, not simulation randomness).
head -c 1024 /dev/urandom >"$work/munge/munge.key" && chmod 400 "$work/munge/munge.key"
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed" || { dump_logs; skip "munged does not start"; }

cat >"$work/slurm.conf" <<CONF
ClusterName=swarmsimtest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -f "$SLURM_CONF" || { dump_logs; skip "slurmctld does not start"; }
slurmd -f "$SLURM_CONF" || { dump_logs; skip "slurmd does not start"; }
for _ in $(seq 60); do
  state=$(sinfo -h -N -o %T 2>/dev/null | head -1 || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || { dump_logs; skip "the node did not come up (state '$state')"; }

sweep=$src/tests/experiments/tiny_sweep.yaml
"$swarmsim" sweep "$sweep" --out "$work/slurm" --slurm --slurm-tasks 4
job=$(sbatch --parsable "$work/slurm/sweep.sbatch")
echo "submitted array job $job"
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$job" 2>/dev/null)" ] || { dump_logs; echo "FAIL: array job $job still queued or running"; exit 1; }
logs=$(ls "$work"/slurm/slurm-"$job"_*.out 2>/dev/null | wc -l)
[ "$logs" -eq 4 ] || { dump_logs; echo "FAIL: $logs of 4 array task logs"; exit 1; }
for k in 0 1 2 3; do
  grep -q "shard $k/4 has" "$work"/slurm/slurm-"$job"_*.out || { cat "$work"/slurm/slurm-*.out; echo "FAIL: no task ran shard $k/4"; exit 1; }
done

source "$src/tests/experiments/same_as_one_process.sh"
same_as_one_process slurm "the Slurm array of 4 tasks"
