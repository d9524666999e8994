#!/usr/bin/env bash
# Exit codes of every trackpilot binary (README, "Exit codes"): --version and --help exit 0 and
# --version prints the same "NAME VERSION (git REV)" everywhere; an unknown option, a missing
# file and a bad parameter exit 2, the code systemd's RestartPreventExitStatus=2 recognises.
set -u
bin="$1"
src="${2:-}"
fail=0
versions=()
check() {  # expected-code description command...
  local want="$1" what="$2"; shift 2
  "$@" >/tmp/tp_exit_out.$$ 2>&1 </dev/null
  local got=$?
  if [ "$got" != "$want" ]; then
    echo "FAIL: $what: exit $got, want $want: $*"; sed 's/^/    /' /tmp/tp_exit_out.$$ | head -5
    fail=1
  fi
}
n=0
for exe in "$bin"/tp-*; do
  case "$(basename "$exe")" in tp-cyclone-reader) continue ;; esac  # a test tool (Cyclone DDS)
  name="$(basename "$exe")"
  n=$((n + 1))
  check 0 "$name --version" "$exe" --version
  v="$(timeout 20 "$exe" --version 2>/dev/null | head -1)"
  case "$v" in
    "$name "*" (git "*")") versions+=("${v#"$name "}") ;;
    *) echo "FAIL: $name --version printed '$v'"; fail=1 ;;
  esac
  check 0 "$name --help" timeout 20 "$exe" --help
  check 2 "$name unknown option" timeout 20 "$exe" --no-such-option-xyz
done
# Parameter and file errors of a service.
check 2 "motor_io missing config file" timeout 20 "$bin/tp-motor-io" --config /nonexistent.yaml
check 2 "motor_io unknown parameter" timeout 20 "$bin/tp-motor-io" --set no.such.param=1
check 2 "motor_io out-of-range parameter" timeout 20 "$bin/tp-motor-io" --set motor_io.rate_hz=-5
check 2 "control bad --clock" timeout 20 "$bin/tp-control" --clock sundial
check 2 "guidance bad domain" timeout 20 "$bin/tp-guidance" --domain 999
# The web page off loopback needs an auth file; a missing one is a parameter error.
if [ -n "$src" ]; then
  prof="$src/deploy/dds/trackpilot.xml"
  check 2 "station serve off loopback without --auth-file" timeout 20 "$bin/tp-station" serve \
    --bind 0.0.0.0 --port 0 --domain 229 --profile "$prof"
  check 2 "station serve --auth-file missing" timeout 20 "$bin/tp-station" serve \
    --bind 0.0.0.0 --port 0 --domain 229 --profile "$prof" --auth-file /nonexistent/auth
fi
distinct="$(printf '%s\n' "${versions[@]}" | sort -u | wc -l)"
if [ "$distinct" != 1 ]; then
  echo "FAIL: binaries print $distinct different versions:"; printf '  %s\n' "${versions[@]}" | sort -u
  fail=1
fi
rm -f /tmp/tp_exit_out.$$
if [ "$n" -lt 10 ]; then echo "FAIL: only $n binaries found in $bin"; fail=1; fi
echo "checked $n binaries, version ${versions[0]:-none}"
if [ "$fail" = 0 ]; then echo "1 passed, 0 failed"; exit 0; fi
echo "0 passed, 1 failed"; exit 1
