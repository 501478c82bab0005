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
"$swarmsim" sweep "$sweep" --out "$work/one" --threads 1 >"$work/one.log" 2>&1
"$swarmsim" collect "$work/mpi" >/dev/null
"$swarmsim" collect "$work/one" >/dev/null
if ! cmp "$work/mpi/results.md" "$work/one/results.md"; then
  echo "FAIL: 2 MPI ranks and one process give different tables"; diff "$work/mpi/results.md" "$work/one/results.md"; exit 1
fi
for cell in "$work"/one/*/; do
  name=$(basename "$cell")
  cmp "$cell/digest.txt" "$work/mpi/$name/digest.txt" || { echo "FAIL: digest of $name differs"; exit 1; }
done
echo "OK: 2 MPI ranks == 1 process ($(ls -d "$work"/one/*/ | wc -l) cells)"; tail -1 "$work/one/results.md"
