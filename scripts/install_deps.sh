#!/usr/bin/env bash
# Installs everything pcl_hierarchical_seg needs to build, test and run, from Debian packages.
# Idempotent: packages already present are not touched, and apt-get update runs at most once.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libpcl-dev pcl-tools          # PCL 1.13 (pulls in FLANN, Eigen, Boost, VTK 9.1)
  libeigen3-dev libflann-dev libboost-dev
  libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  xvfb xauth                    # offscreen rendering of the viewer's screenshots
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "[install_deps] all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "[install_deps] installing: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
