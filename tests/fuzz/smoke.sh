#!/usr/bin/env bash
# CI smoke of one fuzz target: its seeds and committed corpus, then new inputs, bounded in count
# and time. Usage: smoke.sh FUZZ_BUILD_DIR TARGET CORPUS_DIR WORK_DIR [RUNS] [SECONDS]
set -euo pipefail
build=$1 target=$2 corpus=$3 work=$4 runs=${5:-${SWARMSIM_FUZZ_RUNS:-4000}} seconds=${6:-${SWARMSIM_FUZZ_SECONDS:-15}}
rm -rf "$work"
mkdir -p "$work/new"
dict=()
source_dir=$(cd "$(dirname "$0")" && pwd)
if grep -Eq "SWARMSIM_FUZZ_YAML_TARGETS.* $target( |\))" "$source_dir/targets.cmake"; then dict=(-dict="$build/yaml.dict"); fi
# A failed huge malloc returns null as in production (libhdf5 tries one on a corrupt length field).
export ASAN_OPTIONS="allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$source_dir/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# New inputs go to $work/new (the first folder), never into the source tree.
# A fixed seed: the same binary and corpus try the same inputs, so CI does not flake.
exec "$build/fuzz_$target" -seed=1 -runs="$runs" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
  -artifact_prefix="$work/" -print_final_stats=1 "${dict[@]}" "$work/new" "$build/seeds/$target" "$corpus"
