#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang++-14 with ASan + UBSan) into
# ${TP_BUILD_DIR:-build}/fuzz if needed, runs each for ${TP_FUZZ_RUNS:-1000000} executions over
# its corpus (tests/fuzz/corpus/<target>) and prints a table: target, executions, findings
# (crashes, sanitizer reports, timeouts > 10 s, > 2 GB), seconds. Exits non-zero on any finding.
#   deploy/fuzz.sh                    # every target
#   deploy/fuzz.sh fuzz_cdr fuzz_bag  # some
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TP_BUILD_DIR:-$top/build}/fuzz"
runs="${TP_FUZZ_RUNS:-1000000}"
all=(fuzz_mission_yaml fuzz_mission_csv fuzz_params fuzz_bag fuzz_cdr)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")

# The same configure as the main build's step (tests/fuzz/CMakeLists.txt); others build in this
# tree too, hence the lock.
echo "fuzz: building ${targets[*]} in $build"
flock /tmp/tp-build.lock bash -c '
  cmake -S "$1/tests/fuzz/targets" -B "$2" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  shift 2
  cmake --build "'"$build"'" --target "$@"' _ "$top" "$build" "${targets[@]}"

rows=()
failed=0
for t in "${targets[@]}"; do
  echo "fuzz: $t: $runs runs ..."
  out=$("$top/tests/fuzz/run_fuzzer.sh" "$build/$t" "$top/tests/fuzz/corpus/$t" \
    "$build/work-long/$t" -runs="$runs") && rc=0 || rc=$?
  result=$(printf '%s\n' "$out" | sed -n 's/^fuzz-result: //p' | tail -1)
  [ -n "$result" ] || result="$t 0 1 0"
  read -r _ execs findings seconds <<<"$result"
  if [ "$rc" -ne 0 ]; then
    printf '%s\n' "$out" | grep -v '^fuzz-result: '
    failed=1
  fi
  echo "fuzz: $t: $execs executions, $findings findings, ${seconds} s"
  rows+=("$t $execs $findings $seconds")
done

printf '\n%-20s %12s %8s %9s\n' target executions crashes seconds
for r in "${rows[@]}"; do
  read -r t execs findings seconds <<<"$r"
  printf '%-20s %12s %8s %9s\n' "$t" "$execs" "$findings" "$seconds"
done
if [ "$failed" -ne 0 ]; then
  echo "fuzz: FAILED; the inputs are in $build/work-long/<target>/artifacts"
  exit 1
fi
