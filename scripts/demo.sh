#!/usr/bin/env bash
# The README's first command: installs the dependencies, builds, and runs the main job on the
# bundled sample cloud,
#     hps_segment data/sample/cup_socket.pcd -o OUT/cup_socket_segments.pcd --json OUT/cup_socket_segments.json
# then prints where the outputs are.
# Usage: scripts/demo.sh [OUT_DIR]           (default: out/demo)
# Env: HPS_BUILD_DIR (build), HPS_DEMO_INPUT (another cloud instead of the sample),
#      HPS_SKIP_SETUP=1 to skip installing and building (run the job on an existing build).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${HPS_BUILD_DIR:-build}
OUT_DIR=${1:-out/demo}
SAMPLE=${HPS_DEMO_INPUT:-data/sample/cup_socket.pcd}
# The command that made the bundled sample (data/sample/README.md); a test checks that it still
# reproduces the file byte for byte.
SAMPLE_COMMAND=(--model cup_socket --points 25000 --noise 0.0003 --seed 1)

log() { echo "[demo] $*"; }

if [[ ${HPS_SKIP_SETUP:-0} != 1 ]]; then
  bash scripts/install_deps.sh
  bash scripts/build.sh
fi
BIN_DIR=${HPS_BIN_DIR:-$BUILD_DIR/apps}
[[ -x $BIN_DIR/hps_generate ]] || { log "$BIN_DIR/hps_generate is not built"; exit 1; }
mkdir -p "$OUT_DIR"

if [[ ! -f $SAMPLE ]]; then
  if [[ -n ${HPS_DEMO_INPUT:-} ]]; then
    log "no such cloud: $SAMPLE"
    exit 1
  fi
  # A checkout without the bundled sample (e.g. a sparse one): make it again, the same bytes.
  log "$SAMPLE is missing; generating it: hps_generate ${SAMPLE_COMMAND[*]}"
  SAMPLE=$OUT_DIR/cup_socket.pcd
  "$BIN_DIR/hps_generate" "${SAMPLE_COMMAND[@]}" -o "$SAMPLE"
fi
name=$(basename "${SAMPLE%.*}")
OUT_PCD=$OUT_DIR/${name}_segments.pcd
OUT_JSON=$OUT_DIR/${name}_segments.json

if [[ -x $BIN_DIR/hps_segment ]]; then
  log "segmenting $SAMPLE"
  rm -f "$OUT_PCD" "$OUT_JSON"
  "$BIN_DIR/hps_segment" "$SAMPLE" -o "$OUT_PCD" --json "$OUT_JSON"
  [[ -s $OUT_PCD && -s $OUT_JSON ]] || { log "hps_segment did not write $OUT_PCD and $OUT_JSON"; exit 1; }
  log "done. Outputs:"
  log "  segmented cloud: $(realpath "$OUT_PCD")"
  log "  segments (type, parameters, PCL coefficients of each): $(realpath "$OUT_JSON")"
  log "  look at it:      pcl_viewer $OUT_PCD"
  truth=${SAMPLE%.*}.json
  [[ -f $truth ]] && log "  ground truth of the sample: $(realpath "$truth")"
elif [[ -f apps/hps_segment.cpp ]]; then
  log "apps/hps_segment.cpp is in the tree but $BIN_DIR/hps_segment is not built (did the build fail?)"
  exit 1
else
  # Until the segmentation app lands: show the sample, and the core pipeline on the same model.
  log "hps_segment is not part of this checkout yet; showing the sample and its ground truth instead"
  "$BIN_DIR/hps_generate" --inspect "$SAMPLE"
  if [[ -x $BUILD_DIR/bench/hps_eval_generator ]]; then
    log "the core pipeline on the same model and options (segmentation quality against the truth):"
    "$BUILD_DIR/bench/hps_eval_generator" --models cup_socket --points 25000 --noise 0.0003 --seed 1
  fi
  log "sample cloud: $(realpath "$SAMPLE")"
fi
