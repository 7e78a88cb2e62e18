#!/usr/bin/env bash
# Configures and builds the project (libraries, apps, tests, benchmarks) in ./build.
# Usage: scripts/build.sh [extra cmake configure args, e.g. -DHPS_BUILD_BENCH=OFF]
# Env: HPS_BUILD_DIR (build), HPS_BUILD_TYPE (Release), HPS_JOBS (nproc; each PCL translation
#      unit takes about 1 GB of memory).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${HPS_BUILD_DIR:-build}
JOBS=${HPS_JOBS:-$(nproc)}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="${HPS_BUILD_TYPE:-Release}" "$@"
cmake --build "$BUILD_DIR" -j "$JOBS"
