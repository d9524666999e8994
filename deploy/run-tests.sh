#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test: unit, simulation-in-the-loop (sil),
# system (all processes over Fast DDS against the plant), fault (fault injection at 1x real time,
# needs root for network namespaces and clock steps), fuzz (30 s per libFuzzer target) and the
# benchmarks' smoke tests. Pass ctest options through, e.g.
#   deploy/run-tests.sh -L unit
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$top/deploy/install-deps.sh"
"$top/deploy/build.sh"
cd "${TP_BUILD_DIR:-$top/build}"
ctest --output-on-failure -j"$(nproc)" --timeout 900 "$@"
