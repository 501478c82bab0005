#!/usr/bin/env bash
# The documented fuzz campaign (tests/fuzz/README.md): every target SECONDS on one core, one after
# another, niced; new inputs and findings under WORK/<target>. Usage: campaign.sh FUZZ_BUILD [SECONDS] [WORK]
set -uo pipefail
build=$1 seconds=${2:-600} work=${3:-/tmp/fuzz}
here=$(cd "$(dirname "$0")" && pwd)
source_targets=$(sed -n 's/^set(SWARMSIM_FUZZ_TARGETS \(.*\))/\1/p' "$here/targets.cmake")
export LSAN_OPTIONS="suppressions=$here/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
for t in $source_targets; do
  mkdir -p "$work/$t"
  dict=()
  if grep -Eq "SWARMSIM_FUZZ_YAML_TARGETS.* $t( |\))" "$here/targets.cmake"; then dict=(-dict="$build/tests/fuzz/yaml.dict"); fi
  OMP_WAIT_POLICY=passive OMP_NUM_THREADS=1 nice -n 10 "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" \
    -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/$t/" "${dict[@]}" \
    "$work/$t" "$build/tests/fuzz/seeds/$t" "$here/corpus/$t" > "$work/$t.log" 2>&1
  echo "$t: exit $? $(grep -E '^stat::number_of_executed_units' "$work/$t.log")"
done
