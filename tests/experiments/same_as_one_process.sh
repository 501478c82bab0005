# Sourced by the Slurm and MPI tests: the sweep in $work/$1 (run some distributed way) must give
# the same merged table and per-cell digests as the same sweep in one process.
# usage: same_as_one_process DIR LABEL [sweep args...]; needs $swarmsim, $sweep, $work.
same_as_one_process() {
  local dir=$1 label=$2
  shift 2
  "$swarmsim" sweep "$sweep" --out "$work/one" "$@" >"$work/one.log" 2>&1
  "$swarmsim" collect "$work/$dir" >/dev/null
  "$swarmsim" collect "$work/one" >/dev/null
  if ! cmp "$work/$dir/results.md" "$work/one/results.md"; then
    echo "FAIL: $label and one process give different tables"; diff "$work/$dir/results.md" "$work/one/results.md"; exit 1
  fi
  local cell name
  for cell in "$work"/one/*/; do
    name=$(basename "$cell")
    cmp "$cell/digest.txt" "$work/$dir/$name/digest.txt" || { echo "FAIL: digest of $name differs"; exit 1; }
  done
  echo "OK: $label == 1 process ($(ls -d "$work"/one/*/ | wc -l) cells)"; tail -1 "$work/one/results.md"
}
