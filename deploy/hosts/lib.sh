# Shared by deploy/hosts/*.sh: reads a host's host.env and finds its DDS profile. Source it.
#
#   tp_load_host HOST   sets TP_* from deploy/hosts/HOST/host.env (or $TP_HOST_ENV); a variable
#                       already set in the environment wins, so a test or an operator can
#                       override one value (TP_DOMAIN=7 deploy/hosts/run.sh vehicle).
#   tp_profile          prints the DDS profile to use: TP_PROFILE when the host's addresses are
#                       the profile's own, otherwise a copy rendered with them.

TP_HOSTS_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
TP_DEPLOY_DIR="$(cd "$TP_HOSTS_DIR/.." && pwd)"

tp_load_host() {
  local host="$1" file key value
  file="${TP_HOST_ENV:-$TP_HOSTS_DIR/$host/host.env}"
  [ -f "$file" ] || { echo "no host '$host' ($file); hosts: vehicle surface" >&2; return 2; }
  while IFS= read -r line || [ -n "$line" ]; do
    line="${line%%#*}"
    [[ "$line" =~ ^[[:space:]]*$ ]] && continue
    key="${line%%=*}"; key="$(echo "$key" | tr -d '[:space:]')"; value="${line#*=}"
    value="$(echo "$value" | sed -e 's/^[[:space:]]*//' -e 's/[[:space:]]*$//')"
    [[ "$key" =~ ^TP_[A-Z0-9_]+$ ]] || { echo "$file: bad line '$line'" >&2; return 2; }
    [ -n "${!key+x}" ] || export "$key=$value"
  done <"$file"
  local k
  for k in TP_PROFILE TP_VEHICLE_CONFIG TP_PARAMS; do
    [ -n "${!k:-}" ] && [[ "${!k}" != /* ]] && export "$k=$TP_DEPLOY_DIR/${!k}"
  done
  return 0
}

tp_profile() {
  local defaults self peer out
  case "$TP_HOST" in
    vehicle) self=10.77.0.1; peer=10.77.0.2 ;;
    surface) self=10.77.0.2; peer=10.77.0.1 ;;
    *) echo "$TP_PROFILE"; return 0 ;;
  esac
  if [ "${TP_SELF_IP:-$self}" = "$self" ] && [ "${TP_PEER_IP:-$peer}" = "$peer" ]; then
    echo "$TP_PROFILE"
    return 0
  fi
  out="${TMPDIR:-/tmp}/trackpilot-$TP_HOST-$(id -u)-dds.xml"
  "$TP_HOSTS_DIR/render-profile.sh" "$TP_PROFILE" "$self" "$TP_SELF_IP" "$peer" "$TP_PEER_IP" >"$out" || return 2
  echo "$out"
}
