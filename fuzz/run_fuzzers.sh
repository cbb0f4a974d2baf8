#!/usr/bin/env bash
# Runs each libFuzzer target of a build for SECONDS, JOBS of them at a time (each fuzzer is one
# process on one core), seeded from fuzz/corpus/<seeds> copied into DIR/corpus (the repository's
# seeds stay small). Findings and each fuzzer's log land in DIR/findings. Fails, printing the
# end of the log, when a fuzzer finds a crash, a leak, a timeout or runs out of memory.
#   fuzz/run_fuzzers.sh DIR SECONDS JOBS NAME:SEEDS...
set -euo pipefail
dir=$1 seconds=$2 jobs=$3
shift 3
cd "$(dirname "$0")/.."
mkdir -p "$dir/findings"

run_one() {
  local name=${1%%:*} seeds=${1##*:}
  mkdir -p "$dir/corpus/$seeds"
  cp -n fuzz/corpus/"$seeds"/* "$dir/corpus/$seeds/"
  local log="$dir/findings/$name.log"
  if ! "$dir/fuzz_$name" "$dir/corpus/$seeds" -max_total_time="$seconds" -max_len=65536 \
      -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$dir/findings/$name-" >"$log" 2>&1; then
    echo "fuzz_$name: FAILED after at most $seconds s (log: $log)"
    tail -n 40 "$log"
    return 1
  fi
  echo "fuzz_$name: $seconds s, $(grep -m1 -E '^stat::number_of_executed_units' "$log" |
    awk '{print $2}') inputs, no finding"
}

pids=() failed=0
for pair in "$@"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || failed=1; done
  run_one "$pair" &
  pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
exit $failed
