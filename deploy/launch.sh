#!/usr/bin/env bash
# Starts a named set of trackpilot services (deploy/sets/<set>.set) and keeps them running.
# Ctrl-C / SIGTERM stops all of them cleanly; if one exits, the others are stopped too and the
# launcher exits non-zero naming it.
#
#   deploy/launch.sh <set> [--domain N] [--config FILE] [--profile FILE] [--vehicle-id ID]
#                          [--logs DIR] [--rtf FACTOR] [--start-from MISSION]
#                          [--start-gap SECONDS]
#
# --start-gap: wait that long after starting each service (default 0, or TP_START_GAP_S). With
# DDS Security, Fast DDS 2.9.1 now and then leaves a pair of participants silent when several
# authenticate at once; 1.5 s apart they meet one newcomer at a time (deploy/hosts/run.sh).
#
# Set files: one service a line, "name: command args..." with ${BIN}, ${DEPLOY}, ${DOMAIN},
# ${CONFIG}, ${PROFILE}, ${VEHICLE}, ${RTF} substituted; '#' starts a comment.
set -uo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DEPLOY="$top/deploy"
BIN="${TP_BIN:-${TP_BUILD_DIR:-$top/build}/bin}"
set_name="${1:-}"
[ -n "$set_name" ] || { echo "usage: launch.sh <set> [options]; sets: $(ls "$DEPLOY/sets" | sed 's/\.set$//' | tr '\n' ' ')" >&2; exit 2; }
shift
DOMAIN="${TP_DOMAIN:-0}"; CONFIG="$DEPLOY/config/sim.yaml"; PROFILE="$DEPLOY/dds/trackpilot.xml"
VEHICLE="tp1"; LOGS=""; RTF="10"; GAP="${TP_START_GAP_S:-0}"
while [ $# -gt 0 ]; do
  case "$1" in
    --domain) DOMAIN="$2"; shift 2 ;;
    --config) CONFIG="$2"; shift 2 ;;
    --profile) PROFILE="$2"; shift 2 ;;
    --vehicle-id) VEHICLE="$2"; shift 2 ;;
    --logs) LOGS="$2"; shift 2 ;;
    --rtf) RTF="$2"; shift 2 ;;
    --start-from) PLANT_ARGS="--start-from $2"; shift 2 ;;
    --start-gap) GAP="$2"; shift 2 ;;
    *) echo "launch.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
set_file="$DEPLOY/sets/$set_name.set"
[[ "$GAP" =~ ^[0-9]+(\.[0-9]+)?$ ]] || { echo "launch.sh: --start-gap wants seconds, not '$GAP'" >&2; exit 2; }
[ -f "$set_file" ] || { echo "launch.sh: no set '$set_name' ($set_file)" >&2; exit 2; }
[ -d "$BIN" ] || { echo "launch.sh: no binaries in $BIN: build first (deploy/build.sh)" >&2; exit 2; }
[ -n "$LOGS" ] || LOGS="$(mktemp -d /tmp/trackpilot-logs.XXXXXX)"
mkdir -p "$LOGS"

declare -A PIDS=()
stopping=0
stop_all() {
  stopping=1
  for n in "${!PIDS[@]}"; do kill -TERM "${PIDS[$n]}" 2>/dev/null; done
  for _ in $(seq 50); do
    alive=0
    for n in "${!PIDS[@]}"; do kill -0 "${PIDS[$n]}" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && return
    sleep 0.1
  done
  for n in "${!PIDS[@]}"; do kill -KILL "${PIDS[$n]}" 2>/dev/null; done
}
trap 'echo "launch.sh: stopping $set_name"; stop_all; exit 0' INT TERM

while IFS= read -r line || [ -n "$line" ]; do
  line="${line%%#*}"
  [[ "$line" =~ ^[[:space:]]*$ ]] && continue
  name="${line%%:*}"; name="$(echo "$name" | tr -d '[:space:]')"
  cmd="${line#*:}"
  cmd="${cmd//\$\{BIN\}/$BIN}"; cmd="${cmd//\$\{DEPLOY\}/$DEPLOY}"; cmd="${cmd//\$\{DOMAIN\}/$DOMAIN}"
  cmd="${cmd//\$\{CONFIG\}/$CONFIG}"; cmd="${cmd//\$\{PROFILE\}/$PROFILE}"
  cmd="${cmd//\$\{VEHICLE\}/$VEHICLE}"; cmd="${cmd//\$\{RTF\}/$RTF}"; cmd="${cmd//\$\{PLANT_ARGS\}/${PLANT_ARGS:-}}"
  # shellcheck disable=SC2086
  eval "exec_cmd=($cmd)"
  "${exec_cmd[@]}" >"$LOGS/$name.log" 2>&1 &
  PIDS[$name]=$!
  echo "launch.sh: started $name (pid ${PIDS[$name]}), log $LOGS/$name.log"
  [ "$GAP" = 0 ] || sleep "$GAP"
done <"$set_file"

# Wait for the first one to exit; then stop the rest.
while true; do
  wait -n
  [ $stopping -eq 1 ] && exit 0
  for n in "${!PIDS[@]}"; do
    if ! kill -0 "${PIDS[$n]}" 2>/dev/null; then
      wait "${PIDS[$n]}"; rc=$?
      echo "launch.sh: $n exited (code $rc); stopping the others. Last lines of its log:" >&2
      tail -n 5 "$LOGS/$n.log" >&2
      unset "PIDS[$n]"
      stop_all
      exit 1
    fi
  done
done
