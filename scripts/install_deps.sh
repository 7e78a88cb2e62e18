#!/usr/bin/env bash
# Installs everything pcl_hierarchical_seg needs to build, test and run, from the distribution's
# packages only (Debian 12 "bookworm"; Ubuntu 24.04 has the same packages but is not tested).
# Idempotent: when every package is present nothing is touched (no apt-get update, no root
# needed); otherwise apt-get update runs once and only the missing packages are installed.
# Usage: scripts/install_deps.sh        (as root, or as a user with sudo)
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config # g++ 12 with OpenMP (libgomp), CMake >= 3.16
  libpcl-dev                       # PCL 1.13: the point types, search, io, features we build on
  libeigen3-dev                    # the core's linear algebra (also pulled in by PCL)
  libflann-dev                     # PCL's k-d tree (pcl::search::KdTree)
  libboost-dev                     # Boost.Graph (MST, components), Boost.Geometry (R-tree), Boost.Heap
  libvtk9-dev                      # PCL's io and visualization, the viewer app (listed, not just implied)
  libyaml-cpp-dev                  # parameter files in config/
  nlohmann-json3-dev               # ground-truth and result JSON
  libgtest-dev                     # the test suite (GTest::gtest)
  python3                          # the command-line tests check files with small Python snippets
  pcl-tools                        # pcl_viewer, to look at the outputs
  xvfb xauth libgl1-mesa-dri       # offscreen rendering (xvfb-run) of the viewer's screenshots
)

log() { echo "[install_deps] $*"; }

is_installed() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"
}

if ! command -v dpkg-query >/dev/null || ! command -v apt-get >/dev/null; then
  log "this script needs a Debian-based system (apt-get, dpkg); install these by hand:"
  log "  ${PACKAGES[*]}"
  exit 1
fi

missing=()
for p in "${PACKAGES[@]}"; do
  is_installed "$p" || missing+=("$p")
done

if [[ ${#missing[@]} -gt 0 ]]; then
  SUDO=()
  if [[ $(id -u) -ne 0 ]]; then
    if ! command -v sudo >/dev/null; then
      log "missing: ${missing[*]}"
      log "run this script as root (or install sudo): it has to call apt-get install"
      exit 1
    fi
    SUDO=(sudo)
  fi
  log "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${SUDO[@]}" apt-get update
  "${SUDO[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
  for p in "${missing[@]}"; do
    is_installed "$p" || { log "apt-get did not install $p"; exit 1; }
  done
else
  log "all ${#PACKAGES[@]} packages present"
fi

# PCL 1.13 is the version the module is written against; older ones (Ubuntu 22.04 has 1.12)
# lack APIs it uses.
pcl_version=$(dpkg-query -W -f='${Version}' libpcl-dev)
pcl_version=${pcl_version#*:}
if dpkg --compare-versions "$pcl_version" lt 1.13; then
  log "libpcl-dev is $pcl_version; pcl_hierarchical_seg needs PCL >= 1.13 (Debian 12, Ubuntu 24.04)"
  exit 1
fi
log "PCL $pcl_version, $(cmake --version | head -1), $(g++ --version | head -1)"
