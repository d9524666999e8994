#!/usr/bin/env bash
# Configures and builds trackpilot into ${TP_BUILD_DIR:-build} (Release with debug info).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TP_BUILD_DIR:-$top/build}"
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${TP_BUILD_TYPE:-RelWithDebInfo}" ${TP_CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j"${TP_JOBS:-$(nproc)}"
