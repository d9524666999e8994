#!/usr/bin/env bash
# Connects the secured 4-hop bus chain (bench_bus_chain --secure-only: a source, four relays
# running as fusion, guidance, control and motor_io, and a sink, under DDS Security) N times
# (default 20) and prints a markdown table: connected or not, the time, and the Fast DDS warnings
# the relays logged (TP_DDS_LOG=warning), so that a pair that matched but passes nothing can be
# told apart from a slow handshake. Exit status 1 when any run did not connect in 120 s; the logs
# of those runs are kept (their directory is printed).
#
#   deploy/secure-connect-repeat.sh [N] [PARTICIPANT_PROFILE]
#
# PARTICIPANT_PROFILE: a participant profile of deploy/dds/trackpilot.xml for every endpoint of the
# chain (default trackpilot: shared memory + UDP; trackpilot_udp: UDP on loopback only).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TP_BUILD_DIR:-$top/build}"
n="${1:-20}"
export TP_BENCH_PARTICIPANT_PROFILE="${2:-trackpilot}"
case "$n" in '' | *[!0-9]*) echo "secure-connect-repeat.sh: N must be a number, not '$n'" >&2; exit 2 ;; esac
bench="$build/bin/bench_bus_chain"
[ -x "$bench" ] || { echo "secure-connect-repeat.sh: no $bench (run deploy/build.sh)" >&2; exit 2; }
echo "secured chain, participant profile $TP_BENCH_PARTICIPANT_PROFILE, $n runs"
echo
echo "| run | connected | time s | relay warnings (count: first text) |"
echo "|---:|---|---:|---|"
fails=0
times=()
for i in $(seq 1 "$n"); do
  log="$(mktemp)"
  if TP_DDS_LOG=warning "$bench" --secure-only > "$log" 2>&1; then
    s="$(sed -n 's/^tp_secure connected in \([0-9.]*\) s.*/\1/p' "$log")"
    times+=("$s")
    echo "| $i | yes | $s | - |"
  else
    fails=$((fails + 1))
    dir="$(sed -n 's/.*(logs in \(.*\))$/\1/p' "$log" | tail -1)"
    warn="-"
    if [ -n "$dir" ] && [ -d "$dir" ]; then
      warn="$(cat "$dir"/tp_secure_*.log "$log" 2>/dev/null | sed -n 's/^\[Fast DDS warning \([^]]*\)\] \(.*\)/\1: \2/p' |
        sed 's/[0-9a-f]\{2\}\(\.[0-9a-f]\{2\}\)\{3,\}/GUID/g' | sort | uniq -c | sort -rn | head -3 |
        awk '{c=$1; $1=""; printf "%s%d:%s", (NR>1?"; ":""), c, $0}')"
      [ -n "$warn" ] || warn="none"
    fi
    [ -n "$dir" ] && [ -d "$dir" ] && cp "$log" "$dir/bench.log"
    echo "| $i | **no** (logs in ${dir:-?}) |  | $warn |"
  fi
  rm -f "$log"
done
if [ ${#times[@]} -gt 0 ]; then
  printf '%s\n' "${times[@]}" | sort -n | awk -v n="$n" -v f="$fails" '{ a[NR] = $1 }
    END { printf "\nconnected %d of %d; time min %.2f / median %.2f / max %.2f s\n", NR, n, a[1], a[int((NR + 1) / 2)], a[NR] }'
else
  echo; echo "connected 0 of $n"
fi
[ "$fails" -eq 0 ]
