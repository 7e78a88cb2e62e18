#!/usr/bin/env bash
# Command-line test of hps_segment: a generated box segmented to a labelled PCD (header, body
# against the JSON), SEGMENTS.json and the tree parsed with python3, ASCII output, an XYZ
# input, --config with a YAML file and a command-line option beating it, --print-config,
# --quiet; and bad inputs and arguments, each failing with its exit code and a one-line
# message and leaving no output file behind.
# Usage (from ctest): bash hps_segment.sh <lib dir> <build dir> <source dir>; HPS_BIN_DIR=<build>/apps
set -euo pipefail

BUILD_DIR=${2:?build dir}
BIN_DIR=${HPS_BIN_DIR:-$BUILD_DIR/apps}
SEG=$BIN_DIR/hps_segment
GEN=$BIN_DIR/hps_generate
for b in "$SEG" "$GEN"; do
  [[ -x "$b" ]] || { echo "FAIL: $b is not built"; exit 1; }
done
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
FAILURES=0

fail() {
  echo "FAIL: $*"
  FAILURES=$((FAILURES + 1))
}

# run_expect STATUS NAME ARGS...: runs hps_segment, checks the exit status; output in $WORK/NAME.{out,err}
run_expect() {
  local want=$1 name=$2
  shift 2
  local status=0
  "$SEG" "$@" >"$WORK/$name.out" 2>"$WORK/$name.err" || status=$?
  if [[ $status -ne $want ]]; then
    fail "$name: exit status $status, expected $want (args: $*)"
    sed 's/^/    /' "$WORK/$name.err" | head -5
    return 1
  fi
}

# bad_input NAME FILE PROBLEM: exit 2, one stderr line "[hps_segment] FILE: ...PROBLEM...", no output
bad_input() {
  local name=$1 file=$2 problem=$3
  mkdir -p "$WORK/out_$name"
  run_expect 2 "$name" "$file" -o "$WORK/out_$name/x.pcd" --json "$WORK/out_$name/x.json" || return 0
  [[ $(wc -l <"$WORK/$name.err") -eq 1 ]] || fail "$name: stderr is not one line: $(cat "$WORK/$name.err")"
  grep -qF "[hps_segment] $file: " "$WORK/$name.err" || fail "$name: message does not name the file: $(cat "$WORK/$name.err")"
  grep -qiF -- "$problem" "$WORK/$name.err" || fail "$name: message lacks '$problem': $(cat "$WORK/$name.err")"
  [[ -z $(ls -A "$WORK/out_$name") ]] || fail "$name: left files behind: $(ls -A "$WORK/out_$name")"
}

# bad_usage NAME PROBLEM ARGS...: exit 1 with a one-line message containing PROBLEM
bad_usage() {
  local name=$1 problem=$2
  shift 2
  run_expect 1 "$name" "$@" || return 0
  [[ $(wc -l <"$WORK/$name.err") -eq 1 ]] || fail "$name: stderr is not one line: $(cat "$WORK/$name.err")"
  grep -qF -- "$problem" "$WORK/$name.err" || fail "$name: message lacks '$problem': $(cat "$WORK/$name.err")"
}

# --- help ---------------------------------------------------------------------------------
run_expect 0 help --help || true
for option in -o --json --tree-out --config --cut --epsilon --segments --k-graph --k-normals --threads --ascii --quiet --verbose; do
  grep -q -- "$option" "$WORK/help.out" || fail "--help does not document $option"
done
grep -q 'default: ' "$WORK/help.out" || fail "--help does not show defaults"
grep -q 'Syntax is: .*hps_segment INPUT -o OUTPUT.pcd' "$WORK/help.out" || fail "--help lacks the syntax line"
run_expect 1 noargs || true

# --- a box: labelled PCD, SEGMENTS.json, tree ---------------------------------------------------
"$GEN" --model box --points 8000 --seed 1 -o "$WORK/box.pcd" >/dev/null 2>&1 || fail "hps_generate failed"
if run_expect 0 box "$WORK/box.pcd" -o "$WORK/box_seg.pcd" --json "$WORK/box_seg.json" \
  --tree-out "$WORK/box_tree.json" --threads 2; then
  header=$(head -c 400 "$WORK/box_seg.pcd" | tr -d '\0' | sed -n '1,11p')
  grep -qx 'FIELDS x y z rgb label' <<<"$header" || fail "wrong FIELDS: $header"
  grep -qx 'SIZE 4 4 4 4 4' <<<"$header" || fail "wrong SIZE"
  grep -qx 'TYPE F F F F U' <<<"$header" || fail "wrong TYPE"
  grep -qx 'POINTS 8000' <<<"$header" || fail "POINTS is not the input's 8000"
  grep -qx 'DATA binary' <<<"$header" || fail "not binary by default"
  for stage in Loading Segmenting Writing; do
    grep -q "$stage" "$WORK/box.out" || fail "stdout does not report '$stage'"
  done
  grep -q 'ms' "$WORK/box.out" || fail "stdout shows no stage times"
  grep -q 'clustering' "$WORK/box.err" || fail "no progress on stderr"
  python3 - "$WORK/box_seg.pcd" "$WORK/box_seg.json" "$WORK/box_tree.json" "$WORK/box.pcd" <<'PY' || fail "outputs disagree"
import collections, json, struct, sys
pcd, js, tree_path, source = sys.argv[1:]
doc = json.load(open(js))
assert doc["format"] == "hps_segments" and doc["version"] == 1, doc.get("format")
assert doc["input"]["path"] == source and doc["input"]["points"] == 8000, doc["input"]
assert doc["input"]["normals"] in ("from file", "estimated"), doc["input"]
segments = doc["segments"]
assert segments, "no segments"
count = {"plane": 4, "sphere": 4, "cylinder": 7, "cone": 7, "torus": 8}
names = {"plane": {"normal", "d", "point"}, "sphere": {"center", "radius"},
         "cylinder": {"axis_point", "axis_dir", "radius"}, "cone": {"apex", "axis_dir", "half_angle"},
         "torus": {"center", "axis_dir", "major_radius", "minor_radius"}}
for i, s in enumerate(segments):
    assert s["id"] == i, s["id"]
    for key in ("type", "params", "coefficients", "n_points", "rms", "centroid"):
        assert key in s, (i, key)
    assert s["type"] in count, s["type"]
    assert len(s["coefficients"]) == count[s["type"]], s
    assert set(s["params"]) == names[s["type"]], s["params"]
    assert 0 <= s["rms"] < 0.05, s["rms"]
planes = sum(s["type"] == "plane" for s in segments)
assert planes >= 6, "a box has six faces: %d planes" % planes
p = doc["parameters"]
assert p["k_graph"] == 10 and p["k_normals"] == 20 and p["cut"] == "inlier_test", p
assert p["primitives"] == ["plane", "sphere", "cylinder", "cone", "torus"] and p["threads"] == 2, p
for stage in ("knn", "normals", "clustering", "cut", "refinement", "fitting", "total"):
    assert stage in doc["timings"], stage
# The labelled cloud's body: labels match the segments' sizes.
data = open(pcd, "rb").read()
body = data[data.index(b"DATA binary\n") + 12:]
assert len(body) == 8000 * 20, len(body)
labels = collections.Counter(struct.unpack_from("<I", body, i * 20 + 16)[0] for i in range(8000))
for s in segments:
    assert labels[s["id"]] == s["n_points"], (s["id"], labels[s["id"]], s["n_points"])
assert sum(labels.values()) == 8000
assert set(labels) <= set(range(len(segments))) | {4294967295}, set(labels)
# The tree: inner nodes only, one binary tree over the valid points.
tree = json.load(open(tree_path))
n = tree["points"]
assert tree["format"] == "hps_cluster_tree" and n == doc["input"]["valid_points"], (tree["format"], n)
assert len(tree["nodes"]) == n - 1 and tree["root"] == 2 * n - 2
assert len(tree["point_indices"]) == n
assert tree["nodes"][-1]["size"] == n and tree["nodes"][-1]["parent"] is None
for node in tree["nodes"][:50]:
    assert set(node) >= {"id", "children", "parent", "size", "cost", "rms"}, node
PY
fi

# --- ASCII output, an XYZ input ------------------------------------------------------------
run_expect 0 ascii "$WORK/box.pcd" -o "$WORK/box_ascii.pcd" --ascii --quiet --threads 2 || true
grep -qx 'DATA ascii' "$WORK/box_ascii.pcd" || fail "--ascii did not write ASCII"
[[ ! -s "$WORK/ascii.out" && ! -s "$WORK/ascii.err" ]] || fail "--quiet printed: $(cat "$WORK/ascii.out" "$WORK/ascii.err")"
python3 - "$WORK/box.pcd" "$WORK/box.xyz" <<'PY' || fail "could not write the XYZ copy"
import struct, sys
data = open(sys.argv[1], "rb").read()
body = data[data.index(b"DATA binary\n") + 12:]
size = struct.calcsize("<6fIB")
with open(sys.argv[2], "w") as out:
    out.write("# x, y, z of box.pcd\n")
    for i in range(len(body) // size):
        x, y, z = struct.unpack_from("<3f", body, i * size)
        out.write("%.9g, %.9g, %.9g\n" % (x, y, z))
PY
if run_expect 0 xyz "$WORK/box.xyz" -o "$WORK/box_xyz.pcd" --json "$WORK/box_xyz.json" --threads 2; then
  grep -qx 'POINTS 8000' "$WORK/box_xyz.pcd" || fail "XYZ input: POINTS is not 8000"
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["input"]["normals"] == "estimated", d["input"]' \
    "$WORK/box_xyz.json" || fail "XYZ input: normals not estimated"
fi

# --- --config, and the command line over it ---------------------------------------------------
cat >"$WORK/cfg.yaml" <<'EOF'
# four segments, a larger normal neighbourhood
k_normals: 30
cut: segment_count
segment_count: 4
primitives: [plane, cylinder]
EOF
if run_expect 0 config "$WORK/box.pcd" -o "$WORK/cfg.pcd" --json "$WORK/cfg.json" --config "$WORK/cfg.yaml" --threads 2; then
  python3 - "$WORK/cfg.json" <<'PY' || fail "--config was not applied"
import json, sys
d = json.load(open(sys.argv[1]))
p = d["parameters"]
assert p["k_normals"] == 30 and p["cut"] == "segment_count" and p["segment_count"] == 4, p
assert p["primitives"] == ["plane", "cylinder"], p["primitives"]
assert len(d["segments"]) == 4, len(d["segments"])
assert all(s["type"] in ("plane", "cylinder") for s in d["segments"])
PY
fi
if run_expect 0 override "$WORK/box.pcd" -o "$WORK/ovr.pcd" --json "$WORK/ovr.json" --config "$WORK/cfg.yaml" \
  --k-normals 25 --segments 5 --set min_segment_points=10 --threads 2; then
  python3 - "$WORK/ovr.json" <<'PY' || fail "the command line did not override the config"
import json, sys
d = json.load(open(sys.argv[1]))
p = d["parameters"]
assert p["k_normals"] == 25 and p["segment_count"] == 5 and p["min_segment_points"] == 10, p
assert p["primitives"] == ["plane", "cylinder"], p
assert len(d["segments"]) == 5, len(d["segments"])
PY
fi
run_expect 0 print --print-config --config "$WORK/cfg.yaml" --epsilon 0.02 --k-graph 8 || true
grep -q '^k_graph: 8 ' "$WORK/print.out" || fail "--print-config: k_graph is not 8"
grep -q '^k_normals: 30 ' "$WORK/print.out" || fail "--print-config: k_normals is not the config's 30"
grep -q '^cut: segment_count ' "$WORK/print.out" || fail "--print-config: the config's cut was replaced"
grep -q '^epsilon: 0.02 ' "$WORK/print.out" || fail "--print-config: epsilon is not 0.02"
run_expect 0 print_eps --print-config --epsilon 0.02 || true
grep -q '^cut: stop_at_first_violation ' "$WORK/print_eps.out" || fail "--epsilon did not select the epsilon cut"
# The printed YAML is a config file that reads back to the same parameters.
cp "$WORK/print.out" "$WORK/printed.yaml"
run_expect 0 print_again --print-config --config "$WORK/printed.yaml" || true
cmp -s "$WORK/print.out" "$WORK/print_again.out" || fail "--print-config output does not read back the same"

# --- bad inputs: exit 2, one line naming the file, no output --------------------------------
: >"$WORK/empty.pcd"
head -c 2000 "$WORK/box.pcd" >"$WORK/truncated.pcd"
printf '1 2 3\n4 5 6\n7 8\n' >"$WORK/badline.xyz"
printf '1 2 3\n' >"$WORK/cloud.las"
printf 'nan nan nan\nnan nan nan\n' >"$WORK/nan.xyz"
printf '0 0 0\n1 0 0\n0 1 0\n' >"$WORK/three.xyz"
bad_input missing "$WORK/missing.pcd" "no such file"
bad_input empty "$WORK/empty.pcd" "empty"
bad_input truncated "$WORK/truncated.pcd" "truncated"
bad_input badline "$WORK/badline.xyz" "line 3"
bad_input extension "$WORK/cloud.las" "unknown extension"
bad_input nan "$WORK/nan.xyz" "finite"
bad_input three "$WORK/three.xyz" "only 3 points"

# --- a mesh input: an OFF cube sampled by area, six planes ------------------------------------
printf 'OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n' >"$WORK/cube.off"
if run_expect 0 mesh "$WORK/cube.off" -o "$WORK/cube.pcd" --json "$WORK/cube.json" --mesh-points 6000; then
  python3 - "$WORK/cube.pcd" "$WORK/cube.json" <<'PY' || fail "the mesh's samples or segments are wrong"
import json, sys
header = open(sys.argv[1], "rb").read().split(b"DATA")[0].decode()
points = int(header.split("POINTS")[1].split()[0])
assert points == 6000, points
d = json.load(open(sys.argv[2]))
types = sorted(s["type"] for s in d["segments"])
assert types == ["plane"] * 6, types
sizes = [s["n_points"] for s in d["segments"]]
assert sum(sizes) == 6000 and min(sizes) > 800, sizes  # 1,000 each by area
for s in d["segments"]:
    n = s["params"]["normal"]
    assert max(abs(c) for c in n) > 0.9999, n  # the faces are axis-aligned
PY
fi
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' >"$WORK/short.off"
bad_input shortmesh "$WORK/short.off" "the file ends before vertex 3 of 3"
bad_usage meshzero "--mesh-points: must be a whole number from 1 to 100000000, not '0'" "$WORK/cube.off" -o "$WORK/u.pcd" --mesh-points 0

# --- bad arguments and configs: exit 1, one line ----------------------------------------------
printf 'k_normals: 30\nk_grpah: 3\n' >"$WORK/typo.yaml"
printf 'epsilon: lots\n' >"$WORK/badvalue.yaml"
bad_usage unknown "unknown option '--bogus'" "$WORK/box.pcd" -o "$WORK/u.pcd" --bogus
bad_usage novalue "needs a value" "$WORK/box.pcd" -o
bad_usage noout "missing -o" "$WORK/box.pcd"
bad_usage noinput "missing INPUT" -o "$WORK/u.pcd"
bad_usage twoinputs "one INPUT expected" "$WORK/box.pcd" "$WORK/box.xyz" -o "$WORK/u.pcd"
bad_usage twice "given twice" "$WORK/box.pcd" -o "$WORK/u.pcd" --k-graph 5 --k-graph 6
bad_usage kgraph "--k-graph: parameter 'k_graph' must be a whole number" "$WORK/box.pcd" -o "$WORK/u.pcd" --k-graph ten
bad_usage kzero "k_graph must be >= 1" "$WORK/box.pcd" -o "$WORK/u.pcd" --k-graph 0
bad_usage cut "parameter 'cut' must be" "$WORK/box.pcd" -o "$WORK/u.pcd" --cut fastest
bad_usage set "--set: expected NAME=VALUE" "$WORK/box.pcd" -o "$WORK/u.pcd" --set epsilon
bad_usage setname "unknown parameter 'epsilom'" "$WORK/box.pcd" -o "$WORK/u.pcd" --set epsilom=1
bad_usage segments_cut "--segments needs --cut segment_count" "$WORK/box.pcd" -o "$WORK/u.pcd" --segments 3 --cut inlier_test
bad_usage typo "$WORK/typo.yaml: line 2: unknown parameter 'k_grpah' (did you mean 'k_graph'?)" "$WORK/box.pcd" -o "$WORK/u.pcd" --config "$WORK/typo.yaml"
bad_usage badvalue "$WORK/badvalue.yaml: line 1: parameter 'epsilon' must be a number" "$WORK/box.pcd" -o "$WORK/u.pcd" --config "$WORK/badvalue.yaml"
bad_usage noconfig "$WORK/none.yaml: no such file" "$WORK/box.pcd" -o "$WORK/u.pcd" --config "$WORK/none.yaml"
bad_usage outdir "no such directory" "$WORK/box.pcd" -o "$WORK/no/such/dir/u.pcd"
bad_usage outext "name it .pcd" "$WORK/box.pcd" -o "$WORK/u.ply"
bad_usage same "would overwrite" "$WORK/box.pcd" -o "$WORK/u.pcd" --json "$WORK/u.pcd"
bad_usage overinput "would overwrite" "$WORK/box.pcd" -o "$WORK/box.pcd"
[[ ! -e "$WORK/u.pcd" ]] || fail "a failed run left $WORK/u.pcd"
ls "$WORK" | grep -q '\.tmp\.' && fail "temporary files left: $(ls "$WORK" | grep '\.tmp\.')"

if [[ $FAILURES -ne 0 ]]; then
  echo "$FAILURES check(s) failed"
  exit 1
fi
echo "hps_segment: all checks passed"
