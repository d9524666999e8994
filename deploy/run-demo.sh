#!/usr/bin/env bash
# The main job: install what is missing, build, and fly the paper's lane change (Fig. 6) with
# the whole stack as separate processes over Fast DDS against the simulated plant. Ends with a
# summary and writes out/demo/{summary.json,trajectory.csv,trajectory.png,history.png}.
#
#   deploy/run-demo.sh [mission.yaml] [--rtf FACTOR] [--domain N]
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mission="$top/deploy/missions/lane_change_0p05.yaml"
rtf=10
domain="${TP_DOMAIN:-$(( (RANDOM % 150) + 50 ))}"
while [ $# -gt 0 ]; do
  case "$1" in
    --rtf) rtf="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    -*) echo "run-demo: unknown option $1" >&2; exit 2 ;;
    *) mission="$(realpath "$1")"; shift ;;
  esac
done
"$top/deploy/install-deps.sh"
echo "run-demo: building (first time: a few minutes)"
"$top/deploy/build.sh"
out="$top/out/demo"
logs="$out/logs"
mkdir -p "$logs"
echo "run-demo: starting the simulated stack on DDS domain $domain at ${rtf}x real time (logs: $logs)"
"$top/deploy/launch.sh" sim --domain "$domain" --rtf "$rtf" --logs "$logs" --start-from "$mission" &
launcher=$!
trap 'kill -TERM $launcher 2>/dev/null; wait $launcher 2>/dev/null' EXIT
rc=0
"$top/build/bin/tp-station" run "$mission" --out "$out" --domain "$domain" \
  --profile "$top/deploy/dds/trackpilot.xml" --config "$top/deploy/config/sim.yaml" || rc=$?
if [ $rc -eq 0 ]; then
  echo "run-demo: done. Open $out/trajectory.png (path) and $out/history.png (heading, speed, error)."
else
  echo "run-demo: the mission did not complete (station exit code $rc); see $logs" >&2
fi
exit $rc
