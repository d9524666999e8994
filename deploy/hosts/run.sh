#!/usr/bin/env bash
# Development launch of one host's services, with that host's DDS profile and parameters
# (deploy/hosts/HOST/host.env), through deploy/launch.sh (logs, clean stop, stop-all-on-death):
#
#   deploy/hosts/run.sh vehicle [--with-plant] [launch.sh options]   # vehicle PC
#   deploy/hosts/run.sh surface [launch.sh options]                  # surface PC: station monitor
#
# --with-plant: a bench vehicle host: tp-plant stands in for the drivers, encoders, gyro and
# fixes, every service follows its clock (launch set 'sim'; pass --rtf and --start-from). Without
# it the vehicle host runs set 'vehicle' on the system clock. A TP_* variable set in the
# environment overrides host.env (TP_DOMAIN=7 deploy/hosts/run.sh vehicle). The services start
# 1.5 s apart (TP_START_GAP_S; launch.sh --start-gap): secured participants then authenticate one
# newcomer at a time. On a PC installed with deploy/systemd/install.sh, use the systemd targets
# instead.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=lib.sh
. "$here/lib.sh"
host="${1:-}"
[ -n "$host" ] || { sed -n '2,14p' "$0" >&2; exit 2; }
shift
with_plant=0
args=()
for a in "$@"; do
  if [ "$a" = "--with-plant" ]; then with_plant=1; else args+=("$a"); fi
done
tp_load_host "$host"
profile="$(tp_profile)"
case "$host" in
  vehicle) set_name=vehicle; [ $with_plant -eq 1 ] && set_name=sim ;;
  surface)
    [ $with_plant -eq 0 ] || { echo "run.sh: --with-plant is for the vehicle host" >&2; exit 2; }
    set_name=surface ;;
  *) echo "run.sh: unknown host '$host' (vehicle or surface)" >&2; exit 2 ;;
esac
echo "run.sh: $host host: set '$set_name', domain $TP_DOMAIN, vehicle '$TP_VEHICLE_ID'," \
     "tether $TP_SELF_IP -> $TP_PEER_IP, profile $profile" >&2
exec "$TP_DEPLOY_DIR/launch.sh" "$set_name" --domain "$TP_DOMAIN" --profile "$profile" \
  --config "$TP_PARAMS" --vehicle-id "$TP_VEHICLE_ID" --rtf "${TP_RTF:-1}" \
  --start-gap "${TP_START_GAP_S:-1.5}" "${args[@]}"
