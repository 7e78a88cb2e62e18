#!/usr/bin/env bash
# Packaging test: installs the build tree into a temporary prefix, then configures, builds and
# runs test/package_consumer (find_package(pcl_hierarchical_seg) + one target) against it, and
# compiles every installed header on its own. Proves that a user's project can use the module
# from an install, without the source or build tree.
# Usage (from ctest): bash package_consumer.sh <lib dir> <build dir> <source dir>
set -euo pipefail

BUILD_DIR=${2:?build dir}
SOURCE_DIR=${3:?source dir}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
PREFIX=$WORK/prefix
JOBS=${HPS_JOBS:-2}

fail() {
  echo "FAIL: $*"
  exit 1
}

# --- install --------------------------------------------------------------------------------
cmake --install "$BUILD_DIR" --prefix "$PREFIX" >"$WORK/install.log" 2>&1 ||
  { cat "$WORK/install.log"; fail "cmake --install failed"; }
CONFIG_DIR=$PREFIX/lib/cmake/pcl_hierarchical_seg
for f in pcl_hierarchical_segConfig.cmake pcl_hierarchical_segConfigVersion.cmake \
  pcl_hierarchical_segTargets.cmake; do
  [[ -f "$CONFIG_DIR/$f" ]] || fail "$f not installed in $CONFIG_DIR"
done
for lib in hps_core hps_generator pcl_hierarchical_seg; do
  compgen -G "$PREFIX/lib/lib$lib.*" >/dev/null || fail "lib$lib not installed"
done
[[ -f "$PREFIX/include/pcl_hierarchical_seg/core/plane.h" ]] || fail "headers not installed"
[[ -x "$PREFIX/bin/hps_generate" ]] || fail "hps_generate not installed in bin/"
# The package must not point back into the trees it was built from.
if grep -rlF -e "$(cd "$BUILD_DIR" && pwd)" -e "$(cd "$SOURCE_DIR" && pwd)" "$CONFIG_DIR" >"$WORK/leaks.txt"; then
  fail "installed CMake files refer to the build or source tree: $(cat "$WORK/leaks.txt")"
fi

# --- a user's project against the install -----------------------------------------------------
# The package registry is off so that only the prefix can satisfy find_package.
cmake -S "$SOURCE_DIR/test/package_consumer" -B "$WORK/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
  -DHPS_HEADER_CHECK_DIR="$PREFIX/include" >"$WORK/configure.log" 2>&1 ||
  { cat "$WORK/configure.log"; fail "configuring the consumer failed"; }
grep -q "pcl_hierarchical_seg_DIR:PATH=$CONFIG_DIR" "$WORK/consumer/CMakeCache.txt" ||
  fail "the consumer did not find the package in the install prefix: $(grep pcl_hierarchical_seg_DIR "$WORK/consumer/CMakeCache.txt")"
cmake --build "$WORK/consumer" -j "$JOBS" --target hps_package_consumer >"$WORK/build.log" 2>&1 ||
  { cat "$WORK/build.log"; fail "building the consumer failed"; }
"$WORK/consumer/hps_package_consumer" >"$WORK/run.txt" 2>&1 ||
  { cat "$WORK/run.txt"; fail "the consumer exited non-zero"; }
cat "$WORK/run.txt"
grep -qx 'plane coefficients: 0.6667 -0.3333 0.6667 -1.0000' "$WORK/run.txt" ||
  fail "unexpected coefficients"
grep -qx 'consumer: OK' "$WORK/run.txt" || fail "the consumer did not report OK"

# --- every installed header compiles on its own ------------------------------------------------
cmake --build "$WORK/consumer" -j "$JOBS" --target hps_header_check >"$WORK/headers.log" 2>&1 ||
  { grep -B2 -A10 'error' "$WORK/headers.log" | head -60; fail "an installed header does not compile on its own"; }
n=$(find "$WORK/consumer/header_check" -name '*.cpp' | wc -l)
[[ $n -ge 30 ]] || fail "only $n headers checked"
echo "package_consumer: install, find_package, link, run and $n headers alone: all checks passed"
