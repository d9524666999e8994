#!/usr/bin/env bash
# Runs every fault-injection scenario (ctest label fault) N times (default 10) and prints a
# markdown table: passes, wall time (min / median / max) and the figures each scenario prints
# (min - max over its runs). Exit status 1 unless every run of every scenario passed.
#
#   deploy/fault-repeat.sh [N] [ctest -R regex]     e.g. deploy/fault-repeat.sh 10 Partition
#
# Needs a build (deploy/build.sh) and root (network namespaces, nftables, NFQUEUE). At 1x real
# time the whole table takes N x about 15 minutes (18 scenarios).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TP_BUILD_DIR:-$top/build}"
n="${1:-10}"
filter="${2:-.}"
case "$n" in '' | *[!0-9]*) echo "fault-repeat.sh: N must be a number, not '$n'" >&2; exit 2 ;; esac
[ -d "$build" ] || { echo "fault-repeat.sh: no build in $build (run deploy/build.sh)" >&2; exit 2; }
cd "$build"
mapfile -t tests < <(ctest -N -L fault -R "$filter" | sed -n 's/^ *Test *#[0-9]*: \(fault_[A-Za-z0-9_]*\)$/\1/p')
[ ${#tests[@]} -gt 0 ] || { echo "fault-repeat.sh: no fault test matches '$filter'" >&2; exit 2; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
total=$(( ${#tests[@]} * n ))
k=0
for t in "${tests[@]}"; do
  for i in $(seq 1 "$n"); do
    k=$((k + 1))
    start=$(date +%s.%N)
    if ctest -R "^${t}\$" -V > "$out/$t.$i.log" 2>&1 && grep -q "100% tests passed" "$out/$t.$i.log"; then
      ok=pass
    else
      ok=FAIL
    fi
    secs=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
    echo "$ok $secs" > "$out/$t.$i.result"
    printf 'fault-repeat: [%d/%d] %s run %d: %s in %.0f s\n' "$k" "$total" "$t" "$i" "$ok" "$secs" >&2
  done
done
python3 - "$out" "$n" "${tests[@]}" <<'EOF'
import re, statistics, sys
out, n, tests = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
print("| scenario | passed | wall s (min / median / max) | figures (min - max) |")
print("|---|---:|---|---|")
bad = 0
for t in tests:
    passes, secs, figs = 0, [], {}
    for i in range(1, n + 1):
        ok, s = open(f"{out}/{t}.{i}.result").read().split()
        passes += ok == "pass"
        secs.append(float(s))
        for m in re.finditer(r"figure: (\S+) (\S+)", open(f"{out}/{t}.{i}.log").read()):
            try:
                figs.setdefault(m.group(1), []).append(float(m.group(2)))
            except ValueError:
                pass
    bad += n - passes
    f = "; ".join(f"{k} {min(v):.3g} - {max(v):.3g}" for k, v in sorted(figs.items()))
    print(f"| {t[len('fault_'):]} | {passes}/{n} | {min(secs):.0f} / {statistics.median(secs):.0f}"
          f" / {max(secs):.0f} | {f} |")
sys.exit(1 if bad else 0)
EOF
