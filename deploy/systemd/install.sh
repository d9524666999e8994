#!/usr/bin/env bash
# Installs one host's trackpilot services as systemd units. Safe to run again (after a rebuild, or
# after editing /etc/trackpilot/host.env): it copies only what changed and says what it does.
#
#   deploy/systemd/install.sh vehicle|surface [--keystore KS | --insecure] [--prefix DIR]
#                             [--bin DIR] [--root DIR] [--enable]
#
#   --keystore KS copy this host's DDS Security enclaves (KS/enclaves/<host>/, made by tp-keys
#                 init) to /etc/trackpilot/keys, root-only; the units hand each service its own
#                 enclave as systemd credentials. Without it the enclaves must be there already.
#   --insecure    units without DDS Security (no credentials; TP_INSECURE=1 in host.env): any
#                 participant on the tether may command the vehicle. Every Health warns.
#   --prefix DIR  where binaries and the deploy folder go (default /opt/trackpilot)
#   --bin DIR     the built binaries (default ${TP_BUILD_DIR:-build}/bin of this checkout)
#   --root DIR    install under DIR instead of / (packaging, checks); no user, no systemctl
#   --enable      systemctl enable trackpilot-<host>.target (start at boot)
#
# What goes where:
#   PREFIX/bin/tp-*                the host's programs
#   PREFIX/deploy/                 configs, DDS profiles, host files, missions, launch scripts
#   PREFIX/libexec/tp-wait-address waits for the tether address before a service starts
#   /etc/trackpilot/host.env       the units' EnvironmentFile, from deploy/hosts/<host>/host.env
#                                  with absolute paths; kept if it exists (it is yours to edit)
#   /etc/trackpilot/dds.xml        deploy/dds/<host>.xml with host.env's TP_SELF_IP/TP_PEER_IP
#   /etc/systemd/system/           trackpilot-*.service, trackpilot-<host>.target
#   /etc/trackpilot/keys/          enclaves/<host>/<service>/ (0700 root; keys 0600): --keystore
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
top="$(cd "$here/../.." && pwd)"
host="${1:-}"
case "$host" in
  vehicle) units=(trackpilot-motor-io trackpilot-fusion trackpilot-guidance trackpilot-control
                  trackpilot-control-standby trackpilot-plant)
           programs=(tp-motor-io tp-fusion tp-guidance tp-control tp-plant tp-station)
           defaults=(10.77.0.1 10.77.0.2) ;;
  surface) units=(trackpilot-station)
           programs=(tp-station)
           defaults=(10.77.0.2 10.77.0.1) ;;
  *) sed -n '2,15p' "$0" >&2; exit 2 ;;
esac
shift
prefix=/opt/trackpilot
bin="${TP_BUILD_DIR:-$top/build}/bin"
root=""
enable=0
keystore=""
insecure=0
while [ $# -gt 0 ]; do
  case "$1" in
    --keystore) keystore="$2"; shift 2 ;;
    --insecure) insecure=1; shift ;;
    --prefix) prefix="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --root) root="$(mkdir -p "$2" && cd "$2" && pwd)"; shift 2 ;;
    --enable) enable=1; shift ;;
    *) echo "install.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ "$prefix" == /* ]] || { echo "install.sh: --prefix must be absolute" >&2; exit 2; }
if [ -n "$keystore" ] && [ $insecure -eq 1 ]; then
  echo "install.sh: --keystore and --insecure contradict each other" >&2
  exit 2
fi
if [ -n "$keystore" ] && [ ! -d "$keystore/enclaves/$host" ]; then
  echo "install.sh: no $keystore/enclaves/$host (make the keystore with tp-keys init)" >&2
  exit 2
fi
if [ -z "$root" ] && [ "$(id -u)" -ne 0 ]; then
  echo "install.sh: run as root (or with --root DIR)" >&2
  exit 1
fi
for p in "${programs[@]}"; do
  [ -x "$bin/$p" ] || { echo "install.sh: no $bin/$p: build first (deploy/build.sh)" >&2; exit 1; }
done

say() { echo "install.sh: $*"; }
# put SRC DEST MODE: copy when different, say which.
put() {
  local src="$1" dest="$2" mode="$3"
  if [ -f "$dest" ] && cmp -s "$src" "$dest"; then
    say "unchanged $dest"
  else
    install -D -m "$mode" "$src" "$dest"
    say "installed $dest"
  fi
}
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# Programs and the deploy folder (relative paths inside it, e.g. the slip curve, keep working).
for p in "${programs[@]}"; do put "$bin/$p" "$root$prefix/bin/$p" 755; done
put "$here/tp-wait-address" "$root$prefix/libexec/tp-wait-address" 755
while IFS= read -r f; do
  mode=644
  [ -x "$top/deploy/$f" ] && mode=755
  put "$top/deploy/$f" "$root$prefix/deploy/$f" "$mode"
done < <(cd "$top/deploy" && find config dds missions sets hosts launch.sh -type f | sort)

# host.env: the administrator's once installed.
etc="$root/etc/trackpilot"
sed -e "s|^TP_PROFILE=.*|TP_PROFILE=/etc/trackpilot/dds.xml|" \
    -e "s|^TP_VEHICLE_CONFIG=\([^/].*\)|TP_VEHICLE_CONFIG=$prefix/deploy/\1|" \
    -e "s|^TP_PARAMS=\([^/].*\)|TP_PARAMS=$prefix/deploy/\1|" \
    "$top/deploy/hosts/$host/host.env" >"$tmp/host.env"
[ $insecure -eq 0 ] || printf '%s\n' "# install.sh --insecure: no DDS Security (every Health warns)" \
  "TP_INSECURE=1" >>"$tmp/host.env"
if [ -f "$etc/host.env" ]; then
  installed_host="$(sed -n 's/^TP_HOST=//p' "$etc/host.env")"
  if [ "$installed_host" != "$host" ]; then
    echo "install.sh: $etc/host.env is for host '$installed_host', not '$host'; move it away" \
         "first" >&2
    exit 1
  fi
  if cmp -s "$tmp/host.env" "$etc/host.env"; then
    say "unchanged $etc/host.env"
  else
    say "kept $etc/host.env (edited here; the shipped one is $etc/host.env.default)"
  fi
  put "$tmp/host.env" "$etc/host.env.default" 644
else
  put "$tmp/host.env" "$etc/host.env" 644
fi
self_ip="$(sed -n 's/^TP_SELF_IP=//p' "$etc/host.env")"
peer_ip="$(sed -n 's/^TP_PEER_IP=//p' "$etc/host.env")"
"$top/deploy/hosts/render-profile.sh" "$top/deploy/dds/$host.xml" "${defaults[0]}" "$self_ip" \
  "${defaults[1]}" "$peer_ip" >"$tmp/dds.xml"
put "$tmp/dds.xml" "$etc/dds.xml" 644
say "DDS profile: this host $self_ip, peer $peer_ip (from $etc/host.env)"

# Units, with the prefix written in.
for u in "${units[@]}" "trackpilot-$host"; do
  f="$here/$u.service"
  [ -f "$f" ] || f="$here/$u.target"
  if [ $insecure -eq 1 ]; then
    sed -e "s|/opt/trackpilot|$prefix|g" -e '/^LoadCredential=/d' "$f" >"$tmp/$(basename "$f")"
  else
    sed "s|/opt/trackpilot|$prefix|g" "$f" >"$tmp/$(basename "$f")"
  fi
  put "$tmp/$(basename "$f")" "$root/etc/systemd/system/$(basename "$f")" 644
done

# DDS Security enclaves: root-only; systemd reads them as root and hands each service its own.
keys="$root/etc/trackpilot/keys"
if [ -n "$keystore" ]; then
  install -d -m 700 "$keys" "$keys/enclaves" "$keys/enclaves/$host"
  for e in "$keystore/enclaves/$host"/*/; do
    name="$(basename "$e")"
    install -d -m 700 "$keys/enclaves/$host/$name"
    for f in identity_ca.cert.pem permissions_ca.cert.pem governance.p7s cert.pem key.pem permissions.p7s; do
      put "$e/$f" "$keys/enclaves/$host/$name/$f" 600
    done
  done
elif [ $insecure -eq 0 ] && [ ! -d "$keys/enclaves/$host" ]; then
  say "WARNING: no DDS Security enclaves in $keys/enclaves/$host: the services will not start" \
      "until you run install.sh $host --keystore KS (tp-keys init KS) or install --insecure"
fi

if [ -n "$root" ]; then
  say "installed under $root: no user created, systemctl not run"
  exit 0
fi
if ! id trackpilot >/dev/null 2>&1; then
  useradd --system --no-create-home --home-dir /nonexistent --shell /usr/sbin/nologin trackpilot
  say "created system user trackpilot"
else
  say "user trackpilot exists"
fi
if [ -d /run/systemd/system ]; then
  systemctl daemon-reload
  say "systemctl daemon-reload"
  if [ $enable -eq 1 ]; then
    systemctl enable "trackpilot-$host.target"
    say "enabled trackpilot-$host.target (starts at boot)"
  fi
  say "start: systemctl start trackpilot-$host.target; logs: journalctl -u 'trackpilot-*' -f"
else
  say "systemd is not running here: skipped daemon-reload$([ $enable -eq 1 ] && echo " and enable")"
fi
