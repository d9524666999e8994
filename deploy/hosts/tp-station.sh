#!/usr/bin/env bash
# tp-station on the surface PC with the surface host's domain, DDS profile, parameters, vehicle
# id and clock (deploy/hosts/surface/host.env; TP_* in the environment override it):
#
#   deploy/hosts/tp-station.sh run deploy/missions/lane_change_0p1.yaml --out /tmp/run
#   deploy/hosts/tp-station.sh command pause
#   TP_CLOCK=bus deploy/hosts/tp-station.sh run MISSION --resume-after-link-loss   # bench
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=lib.sh
. "$here/lib.sh"
tp_load_host surface
profile="$(tp_profile)"
top="$(cd "$here/../.." && pwd)"
bin="${TP_BIN:-${TP_BUILD_DIR:-$top/build}/bin}"
exec "$bin/tp-station" "$@" --domain "$TP_DOMAIN" --profile "$profile" --config "$TP_PARAMS" \
  --vehicle-id "$TP_VEHICLE_ID" --clock "$TP_CLOCK"
