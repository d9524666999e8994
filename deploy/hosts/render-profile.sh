#!/usr/bin/env bash
# Writes a host's DDS profile with other tether addresses to stdout:
#   render-profile.sh PROFILE.xml OLD_SELF NEW_SELF OLD_PEER NEW_PEER
# e.g. render-profile.sh deploy/dds/vehicle.xml 10.77.0.1 192.168.50.2 10.77.0.2 192.168.50.1
# Only whole <address> elements are replaced, so 10.77.0.1 never matches inside 10.77.0.10.
set -euo pipefail
[ $# -eq 5 ] || { sed -n '2,5p' "$0" >&2; exit 2; }
profile="$1"; old_self="$2"; new_self="$3"; old_peer="$4"; new_peer="$5"
ipv4='^([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})$'
for ip in "$old_self" "$new_self" "$old_peer" "$new_peer"; do
  [[ "$ip" =~ $ipv4 ]] || { echo "render-profile: '$ip' is not an IPv4 address" >&2; exit 2; }
  for o in "${BASH_REMATCH[@]:1}"; do
    [ "$o" -le 255 ] || { echo "render-profile: '$ip' is not an IPv4 address" >&2; exit 2; }
  done
done
[ "$new_self" != "$new_peer" ] || { echo "render-profile: self and peer are both $new_self" >&2; exit 2; }
[ -f "$profile" ] || { echo "render-profile: no file $profile" >&2; exit 2; }
grep -q "<address>$old_self</address>" "$profile" ||
  { echo "render-profile: $profile has no address $old_self" >&2; exit 2; }
esc() { echo "$1" | sed 's/\./\\./g'; }
# Through placeholders, so swapping the two addresses works too.
sed -e "s|<address>$(esc "$old_self")</address>|<address>@TP_SELF@</address>|g" \
    -e "s|<address>$(esc "$old_peer")</address>|<address>@TP_PEER@</address>|g" "$profile" |
  sed -e "s|@TP_SELF@|$new_self|g" -e "s|@TP_PEER@|$new_peer|g"
