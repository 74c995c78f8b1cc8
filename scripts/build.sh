#!/usr/bin/env bash
# Configures and builds into build/ (Release unless BUILD_TYPE is set). Extra arguments go to
# CMake, e.g. scripts/build.sh -DABCIRL_BUILD_BENCHMARKS=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B "${BUILD_DIR:-build}" -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build "${BUILD_DIR:-build}" --parallel "$(nproc)"
