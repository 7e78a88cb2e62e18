#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the whole test suite (this is what CI runs).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
BUILD_DIR=${HPS_BUILD_DIR:-build}
cd "$BUILD_DIR"
ctest --output-on-failure -j "${HPS_TEST_JOBS:-2}"
