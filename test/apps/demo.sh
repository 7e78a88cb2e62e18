#!/usr/bin/env bash
# Test of the README's first command without its set-up part: the bundled sample is what its
# documented command makes (byte for byte), and scripts/demo.sh runs the main job on it and
# says where the outputs are (or, before hps_segment exists, falls back and still exits 0).
# Usage (from ctest): bash demo.sh <lib dir> <build dir> <source dir>; HPS_BIN_DIR=<build>/apps
set -euo pipefail

BUILD_DIR=$(realpath "${2:?build dir}")
SOURCE_DIR=$(realpath "${3:?source dir}")
BIN_DIR=$(realpath "${HPS_BIN_DIR:-$BUILD_DIR/apps}")
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
FAILURES=0
fail() {
  echo "FAIL: $*"
  FAILURES=$((FAILURES + 1))
}

# --- the bundled sample ------------------------------------------------------------------------
SAMPLE_DIR=$SOURCE_DIR/data/sample
COMMAND='hps_generate --model cup_socket --points 25000 --noise 0.0003 --seed 1 -o cup_socket.pcd'
for f in cup_socket.pcd cup_socket.json README.md; do
  [[ -f $SAMPLE_DIR/$f ]] || fail "data/sample/$f is missing"
done
grep -qF "$COMMAND" "$SAMPLE_DIR/README.md" || fail "data/sample/README.md does not give the command: $COMMAND"
grep -qF 'SAMPLE_COMMAND=(--model cup_socket --points 25000 --noise 0.0003 --seed 1)' \
  "$SOURCE_DIR/scripts/demo.sh" || fail "scripts/demo.sh regenerates the sample with another command"
size=$(stat -c %s "$SAMPLE_DIR/cup_socket.pcd")
[[ $size -lt 1000000 ]] || fail "the sample is $size bytes, over 1 MB"
(cd "$WORK" && ${COMMAND/hps_generate/$BIN_DIR/hps_generate} >/dev/null 2>&1) || fail "the documented command failed"
if ! cmp -s "$WORK/cup_socket.pcd" "$SAMPLE_DIR/cup_socket.pcd" ||
  ! cmp -s "$WORK/cup_socket.json" "$SAMPLE_DIR/cup_socket.json"; then
  fail "the bundled sample is not what its command makes (did the generator change?); regenerate it:
      cd data/sample && ../../build/apps/$COMMAND"
fi

# --- the demo, set-up skipped ------------------------------------------------------------------
run_demo() {
  (cd "$WORK" && HPS_SKIP_SETUP=1 HPS_BIN_DIR="$BIN_DIR" HPS_BUILD_DIR="$BUILD_DIR" \
    bash "$SOURCE_DIR/scripts/demo.sh" "$@")
}
if ! run_demo "$WORK/out" >"$WORK/demo.txt" 2>&1; then
  cat "$WORK/demo.txt"
  fail "scripts/demo.sh exited non-zero"
fi
if [[ -x $BIN_DIR/hps_segment ]]; then
  OUT=$WORK/out/cup_socket_segments
  [[ -s $OUT.pcd && -s $OUT.json ]] || fail "the demo did not write $OUT.pcd and $OUT.json"
  grep -qF "segmented cloud: $OUT.pcd" "$WORK/demo.txt" || fail "the demo does not say where the cloud is"
  grep -qF "$OUT.json" "$WORK/demo.txt" || fail "the demo does not say where the JSON is"
  head -c 1000 "$OUT.pcd" | tr -d '\0' | grep -qx 'POINTS 25000' || fail "the output cloud does not have the sample's 25000 points"
  python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$OUT.json" || fail "the output JSON does not parse"
else
  grep -q 'hps_segment is not part of this checkout yet' "$WORK/demo.txt" ||
    fail "without hps_segment the demo should say so: $(cat "$WORK/demo.txt")"
fi
# A missing input is an error that names it.
if HPS_DEMO_INPUT="$WORK/none.pcd" run_demo "$WORK/out2" >"$WORK/bad.txt" 2>&1; then
  fail "the demo accepted a missing input"
fi
grep -qF "no such cloud: $WORK/none.pcd" "$WORK/bad.txt" || fail "no clear error for a missing input: $(cat "$WORK/bad.txt")"

if [[ $FAILURES -ne 0 ]]; then
  echo "$FAILURES check(s) failed"
  exit 1
fi
echo "demo: all checks passed"
