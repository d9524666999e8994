#!/usr/bin/env bash
# Runs one libFuzzer target over its committed corpus and fails on any finding.
#   run_fuzzer.sh <fuzzer> <corpus folder> <work folder> [libFuzzer options, e.g. -runs=1000000]
# New inputs go to <work>/new (the committed corpus is only read), crash, leak, timeout and
# out-of-memory inputs to <work>/artifacts. Hangs count: -timeout=10 s per input, and 2 GB RSS.
# The last line is "fuzz-result: <target> <executions> <findings> <seconds>" (deploy/fuzz.sh
# makes its table from it); the exit status is non-zero on any finding.
set -uo pipefail
[ $# -ge 3 ] || { echo "usage: $0 <fuzzer> <corpus> <work> [options]" >&2; exit 2; }
fuzzer=$1 corpus=$2 work=$3
shift 3
name=$(basename "$fuzzer")
[ -x "$fuzzer" ] || { echo "$name: $fuzzer is not built" >&2; exit 2; }
[ -d "$corpus" ] || { echo "$name: no corpus folder $corpus" >&2; exit 2; }
rm -rf "$work"
mkdir -p "$work/new" "$work/artifacts"
log="$work/fuzz.log"
start=$(date +%s.%N)
# A small quarantine: the default 256 MB makes every allocation touch fresh pages, which costs
# most of the run on a VM; use-after-free is still caught for recently freed memory.
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:quarantine_size_mb=16:malloc_context_size=10}" \
UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
  "$fuzzer" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "$@" "$work/new" "$corpus" >"$log" 2>&1
rc=$?
end=$(date +%s.%N)
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
findings=$(find "$work/artifacts" -type f | wc -l)
seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
if [ "$rc" -ne 0 ] || [ "$findings" -ne 0 ]; then
  [ "$findings" -ne 0 ] || findings=1  # died without writing its input: still a finding
  tail -n 60 "$log"
  echo "$name: FAILED (exit $rc); inputs in $work/artifacts, log $log"
else
  grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)' "$log" | tail -2
fi
echo "fuzz-result: $name ${execs:-0} $findings $seconds"
[ "$rc" -eq 0 ] && [ "$findings" -eq 0 ]
