#!/usr/bin/env bash
# Runs hps_eval_fit4cad at default parameters over the Fit4CAD training clouds and writes
# bench/results/fit4cad_train.csv (one row per cloud). Builds nothing.
#
#   bench/fit4cad.sh [BUILD_DIR] [extra hps_eval_fit4cad options...]
#
# BUILD_DIR defaults to build/; the data to $HPS_DATA_DIR/fit4cad_train, else
# ../shared/data/fit4cad_train beside the repository. Extra options (e.g. --cut first) are
# passed on; the CSV then still goes to the same file, so use them for experiments only.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
[[ $# -gt 0 ]] && shift
tool="$build/bench/hps_eval_fit4cad"
if [[ ! -x "$tool" ]]; then
  echo "fit4cad.sh: $tool not found; build first (cmake --build $build --target hps_eval_fit4cad)" >&2
  exit 1
fi
data="${HPS_DATA_DIR:-$repo/../shared/data}/fit4cad_train"
if [[ ! -d "$data" ]]; then
  echo "fit4cad.sh: no Fit4CAD data in $data (set HPS_DATA_DIR)" >&2
  exit 1
fi
mkdir -p "$repo/bench/results"
out="$repo/bench/results/fit4cad_train.csv"
echo "commit $(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)$(
  git -C "$repo" diff --quiet HEAD -- pcl_hierarchical_seg 2>/dev/null || echo ' (+ local changes)'), data $data"
"$tool" --data "$data" --csv "$out.tmp" "$@"
mv "$out.tmp" "$out"
echo "wrote $out"
