#!/bin/bash
# A 2-rank mpirun sweep gives the same merged table and digests as one process.
# usage: mpi_test.sh SWARMSIM SOURCE_DIR WORK_DIR
set -euo pipefail
swarmsim=$1 src=$2 work=$3
command -v mpirun >/dev/null || { echo "SKIP: mpirun not installed (Debian openmpi-bin)"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
sweep=$src/tests/experiments/tiny_sweep.yaml
mpirun --oversubscribe --allow-run-as-root -np 2 "$swarmsim" sweep "$sweep" --out "$work/mpi" --threads 1 \
  >"$work/mpi.log" 2>&1 || { cat "$work/mpi.log"; exit 1; }
for k in 0 1; do
  grep -q "shard $k/2 has" "$work/mpi.log" || { echo "FAIL: no rank ran shard $k/2"; cat "$work/mpi.log"; exit 1; }
done
source "$src/tests/experiments/same_as_one_process.sh"
same_as_one_process mpi "2 MPI ranks" --threads 1
