#!/usr/bin/env bash
# The README's second command, and what CI runs: installs the dependencies, builds, and runs the
# whole test suite (unit, oracle, ground-truth, command-line and packaging tests).
# Usage: scripts/test.sh [ctest args, e.g. -R apps. or -L core]
# Env: HPS_BUILD_DIR (build), HPS_JOBS (build jobs), HPS_TEST_JOBS (tests run at once: nproc),
#      HPS_SKIP_DEPS=1 to skip the package check (no root, packages known to be there).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${HPS_BUILD_DIR:-build}
start=$SECONDS
if [[ ${HPS_SKIP_DEPS:-0} != 1 ]]; then
  bash scripts/install_deps.sh
fi
bash scripts/build.sh
built=$SECONDS
echo "[test] build finished in $((built - start)) s; running the tests"
# Each test may use OpenMP; idle threads sleep rather than spin, so that tests run side by side
# on few cores do not starve each other.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
status=0
ctest --test-dir "$BUILD_DIR" --output-on-failure --no-tests=error \
  -j "${HPS_TEST_JOBS:-$(nproc)}" --output-junit ctest-results.xml "$@" || status=$?
echo "[test] tests finished in $((SECONDS - built)) s (JUnit report: $BUILD_DIR/ctest-results.xml)"
exit $status
