#!/usr/bin/env bash
# Installs the Debian 12 packages trackpilot needs to build, run and test. Safe to run twice:
# it asks apt only for what is missing. Uses sudo when not run as root.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen    # eProsima Fast DDS 2.9, Fast CDR, IDL generator
  libeigen3-dev                                 # Eigen (fusion, vehicle model)
  libopencv-dev                                 # OpenCV (vision, plots)
  libapriltag-dev                               # AprilTag 3 (vision)
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libsqlite3-dev                                # recorder run files (SQLite)
  libgtest-dev libgmock-dev libbenchmark-dev    # tests and benchmarks
  python3 procps iproute2 nftables              # launch helpers, system tests (nftables: link cuts)
  libcpp-httplib-dev                            # station web page (HTTP server)
  chromium chromium-driver                      # station web page test (headless, WebDriver)
  tshark                                        # monitoring test: RTPS dissector lists topics/types
  cyclonedds-dev cyclonedds-tools               # monitoring test: another vendor's reader, same IDL
  libsystemd-dev                                # sd_notify: Type=notify units with WatchdogSec
  libnetfilter-queue-dev iptables              # fault tests: NFQUEUE delay tool and its rules
  clang-14 libfuzzer-14-dev libclang-rt-14-dev  # fuzz targets (libFuzzer, ASan + UBSan)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: done"
