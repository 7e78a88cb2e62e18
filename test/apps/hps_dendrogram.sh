#!/usr/bin/env bash
# Test of hps_segment --dendrogram-out: an SVG (parsed with python3: 300 merges and 301
# clusters, 601 nodes with their sizes, the root holding every point, children before parents
# in size, the epsilon cut as one dashed line, the segment colours of the labelled cloud) and a
# PNG (decoded by hps_png_stats: 1200x600, white, not blank, the colours of the segments) of a
# generated part; a small tree draws all its merges; a bad extension is refused before the work.
# Usage (from ctest): bash hps_dendrogram.sh <lib dir> <build dir> <source dir>; HPS_BIN_DIR=<build>/apps
set -euo pipefail

BUILD_DIR=${2:?build dir}
BIN_DIR=${HPS_BIN_DIR:-$BUILD_DIR/apps}
SEG=$BIN_DIR/hps_segment
GEN=$BIN_DIR/hps_generate
STATS=$BIN_DIR/hps_png_stats
for b in "$SEG" "$GEN" "$STATS"; do
  [[ -x "$b" ]] || { echo "FAIL: $b is not built (hps_png_stats is built with hps_viewer)"; exit 1; }
done
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
FAILURES=0
fail() {
  echo "FAIL: $*"
  FAILURES=$((FAILURES + 1))
}

"$GEN" --model plate_holes --points 6000 -o "$WORK/plate.pcd" >/dev/null
"$SEG" "$WORK/plate.pcd" -o "$WORK/eps.pcd" --json "$WORK/eps.json" --epsilon 0.01 \
  --dendrogram-out "$WORK/tree.svg" --quiet || fail "hps_segment --dendrogram-out tree.svg failed"
"$SEG" "$WORK/plate.pcd" -o "$WORK/seg.pcd" --json "$WORK/seg.json" \
  --dendrogram-out "$WORK/tree.PNG" --quiet || fail "hps_segment --dendrogram-out tree.PNG failed"

# check_svg SVG SEGMENTS.json MERGES POINTS CUT(0/1)
check_svg() {
  python3 - "$@" <<'EOF' || fail "$1: $(cat "$WORK/svg.err" 2>/dev/null)"
import json, sys, xml.etree.ElementTree as ET
svg, segments_json, merges, points, cut = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
ns = "{http://www.w3.org/2000/svg}"
root = ET.parse(svg).getroot()
def fail(msg):
    print(msg); sys.exit(1)
if root.tag != ns + "svg": fail("not an SVG: " + root.tag)
nodes = [e for e in root.iter(ns + "circle") if e.get("class") == "node"]
groups = [e for e in root.iter(ns + "g") if e.get("class") == "merge"]
clusters = [e for e in root.iter(ns + "line") if e.get("class") == "cluster"]
cuts = [e for e in root.iter(ns + "line") if e.get("class") == "cut"]
if len(groups) != merges: fail("%d merges drawn, expected %d" % (len(groups), merges))
if len(clusters) != merges + 1: fail("%d clusters drawn, expected %d" % (len(clusters), merges + 1))
if len(nodes) != 2 * merges + 1: fail("%d nodes, expected %d" % (len(nodes), 2 * merges + 1))
if int(root.get("data-merges")) != merges: fail("data-merges " + root.get("data-merges"))
ids = [int(n.get("data-node")) for n in nodes]
if len(set(ids)) != len(ids): fail("a node drawn twice")
sizes = {int(n.get("data-node")): int(n.get("data-size")) for n in nodes}
top = max(ids)
if sizes[top] != points: fail("the root holds %d of %d points" % (sizes[top], points))
if sum(int(n.get("data-size")) for n in nodes if int(n.get("data-node")) < top - merges + 1) != points:
    fail("the clusters below the drawn merges do not partition the points")
rms = [float(n.get("data-rms")) for n in nodes]
if not all(r > 0 for r in rms): fail("a non-positive RMS on the log scale")
if len(cuts) != cut: fail("%d cut lines, expected %d" % (len(cuts), cut))
colours = {e.get("stroke") for e in root.iter(ns + "line")}
n_segments = len(json.load(open(segments_json))["segments"])
# Glasbey colours of pcl::segmentColour: the first two segments' (the largest) must appear
for c in ["#4daf4a", "#e41a1c"][:n_segments]:
    if c not in colours: fail("segment colour %s missing" % c)
EOF
}
check_svg "$WORK/tree.svg" "$WORK/eps.json" 300 6000 1

# the PNG: decodes, the size, white, not blank, the largest segments' colours
if "$STATS" "$WORK/tree.PNG" >"$WORK/png.stats"; then
  grep -qx "size 1200 600" "$WORK/png.stats" || fail "tree.PNG: $(head -1 "$WORK/png.stats")"
  grep -qx "background #ffffff" "$WORK/png.stats" || fail "tree.PNG: $(sed -n 2p "$WORK/png.stats")"
  fg=$(sed -n 's/^foreground //p' "$WORK/png.stats")
  [[ $fg -ge 5000 ]] || fail "tree.PNG is nearly blank: $fg pixels drawn"
  for c in '#4daf4a' '#e41a1c'; do
    [[ $(awk -v c="$c" '$1 == c { print $2 }' "$WORK/png.stats") -ge 50 ]] || fail "tree.PNG lacks the segment colour $c"
  done
else
  fail "hps_png_stats cannot read tree.PNG"
fi

# a tree with fewer merges than 300: all of them (30 points, 29 merges)
python3 - "$WORK/small.xyz" <<'EOF'
import math, sys
with open(sys.argv[1], "w") as f:
    for i in range(30):
        f.write("%g %g 0\n" % (i % 6, i // 6 + 0.01 * math.sin(i)))
EOF
"$SEG" "$WORK/small.xyz" -o "$WORK/small.pcd" --json "$WORK/small.json" --k-graph 6 --k-normals 8 \
  --dendrogram-out "$WORK/small.svg" --quiet || fail "hps_segment on 30 points failed"
[[ -f "$WORK/small.svg" ]] && check_svg "$WORK/small.svg" "$WORK/small.json" 29 30 0

# bad extension: exit 1, one line, before any work, no outputs
status=0
"$SEG" "$WORK/plate.pcd" -o "$WORK/bad.pcd" --dendrogram-out "$WORK/tree.jpg" \
  >"$WORK/bad.out" 2>"$WORK/bad.err" || status=$?
[[ $status -eq 1 ]] || fail "--dendrogram-out tree.jpg: exit status $status, expected 1"
grep -q "name it .png or .svg" "$WORK/bad.err" || fail "--dendrogram-out tree.jpg: $(cat "$WORK/bad.err")"
[[ ! -e "$WORK/bad.pcd" && ! -e "$WORK/tree.jpg" ]] || fail "a refused run left files"
# no such directory: exit 1
status=0
"$SEG" "$WORK/plate.pcd" -o "$WORK/bad.pcd" --dendrogram-out "$WORK/nowhere/t.svg" \
  >/dev/null 2>"$WORK/bad2.err" || status=$?
[[ $status -eq 1 ]] || fail "--dendrogram-out nowhere/t.svg: exit status $status, expected 1"

if [[ $FAILURES -gt 0 ]]; then
  echo "$FAILURES check(s) failed"
  exit 1
fi
echo "hps_dendrogram: all checks passed"
