#!/usr/bin/env bash
# The documented fuzz campaign (tests/fuzz/README.md): every target SECONDS of one core, one after
# another, niced (FUZZ_NICE, default 10; 0 where other runs would starve it); the corpus grows in
# WORK/<target>/. A finding (crash-*, leak-*, timeout-*, oom-* in WORK/<target>-findings/) ends a
# libFuzzer run, so the target is restarted until its time is used up.
# Usage: campaign.sh FUZZ_BUILD [SECONDS] [WORK] [TARGET...]
set -uo pipefail
build=$1 seconds=${2:-600} work=${3:-/tmp/fuzz}
shift $(($# < 3 ? $# : 3))
here=$(cd "$(dirname "$0")" && pwd)
targets=${*:-$(sed -n 's/^set(SWARMSIM_FUZZ_TARGETS \(.*\))/\1/p' "$here/targets.cmake")}
# A failed huge malloc returns null as in production (libhdf5 tries one on a corrupt length field).
export ASAN_OPTIONS="allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$here/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export OMP_WAIT_POLICY=passive OMP_NUM_THREADS=1
total=0
for t in $targets; do
  mkdir -p "$work/$t" "$work/$t-findings"
  dict=()
  if grep -Eq "SWARMSIM_FUZZ_YAML_TARGETS.* $t( |\))" "$here/targets.cmake"; then dict=(-dict="$build/tests/fuzz/yaml.dict"); fi
  end=$((SECONDS + seconds)) execs=0 runs=0
  while [ $SECONDS -lt $end ]; do
    runs=$((runs + 1))
    nice -n "${FUZZ_NICE:-10}" "$build/tests/fuzz/fuzz_$t" -max_total_time=$((end - SECONDS)) -timeout=20 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$work/$t-findings/" "${dict[@]}" \
      "$work/$t" "$build/tests/fuzz/seeds/$t" "$here/corpus/$t" > "$work/$t.$runs.log" 2>&1
    # The final stats, or after a finding the last progress line "#N ...".
    n=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$t.$runs.log")
    [ -n "$n" ] || n=$(grep -aoE '^#[0-9]+' "$work/$t.$runs.log" | tail -1 | tr -d '#')
    execs=$((execs + ${n:-0}))
  done
  total=$((total + execs))
  echo "$t: $execs executions in $seconds s, $((runs - 1)) findings: $(ls "$work/$t-findings" | tr '\n' ' ')"
done
echo "total: $total executions"
