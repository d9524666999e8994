#!/usr/bin/env bash
# Checks the unit files of both hosts: installs each host into a scratch root (install.sh --root),
# points the units at the programs there, runs systemd-analyze verify on them, and runs every
# ExecStart= line (host.env substituted, as systemd does) with --print-params, so an option or a
# parameter file the program rejects is found without a systemd. Needs the built binaries
# (${TP_BUILD_DIR:-build}/bin). Exit 0 when every unit is clean.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
have_analyze=1
command -v systemd-analyze >/dev/null || have_analyze=0
[ $have_analyze -eq 1 ] ||
  echo "verify.sh: systemd-analyze not available (apt-get install systemd): unit syntax not checked" >&2
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
rc=0
for host in vehicle surface; do
  "$here/install.sh" "$host" --root "$scratch/$host" >/dev/null
  mkdir -p "$scratch/units-$host"
  for f in "$scratch/$host"/etc/systemd/system/trackpilot-*; do
    sed "s|/opt/trackpilot|$scratch/$host/opt/trackpilot|g" "$f" >"$scratch/units-$host/$(basename "$f")"
  done
  if [ $have_analyze -eq 1 ]; then
    if out="$(systemd-analyze verify "$scratch/units-$host"/* 2>&1)" && [ -z "$out" ]; then
      echo "verify.sh: $host: systemd-analyze verify: $(ls "$scratch/units-$host" | tr '\n' ' ')clean"
    else
      echo "verify.sh: $host: systemd-analyze verify found problems:" >&2
      echo "$out" >&2
      rc=1
    fi
  fi
  # ExecStart= with ${VAR} taken from the installed host.env (paths moved into the scratch root).
  env_file="$scratch/$host/etc/trackpilot/host.env"
  for u in "$scratch/units-$host"/*.service; do
    line="$(sed -n 's/^ExecStart=//p' "$u")"
    while [[ "$line" =~ \$\{([A-Z0-9_]+)\} ]]; do
      key="${BASH_REMATCH[1]}"
      value="$(sed -n "s/^$key=//p" "$env_file" | sed "s|^/etc/|$scratch/$host/etc/|;s|^/opt/trackpilot|$scratch/$host/opt/trackpilot|")"
      [ -n "$value" ] || { echo "verify.sh: $(basename "$u"): \${$key} not in host.env" >&2; rc=1; value=MISSING; }
      line="${line//\$\{$key\}/$value}"
    done
    # shellcheck disable=SC2086
    if out="$($line --print-params 2>&1)"; then
      echo "verify.sh: $host: $(basename "$u"): ExecStart options and parameters accepted"
    else
      echo "verify.sh: $host: $(basename "$u"): ExecStart rejected: $out" >&2
      rc=1
    fi
  done
done
exit $rc
