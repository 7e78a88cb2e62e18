#!/usr/bin/env bash
# Command-line test of hps_generate: listing, generating (binary and ASCII), the PCD header and
# body against the JSON, determinism, --inspect, and that bad arguments fail with a one-line
# error and leave no file behind.
# Usage (from ctest): bash hps_generate.sh <lib dir> <build dir> <source dir>; HPS_BIN_DIR=<build>/apps
set -euo pipefail

BUILD_DIR=${2:?build dir}
BIN=${HPS_BIN_DIR:-$BUILD_DIR/apps}/hps_generate
[[ -x "$BIN" ]] || { echo "FAIL: $BIN is not built"; exit 1; }
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
FAILURES=0

fail() {
  echo "FAIL: $*"
  FAILURES=$((FAILURES + 1))
}

# --- listing and help -------------------------------------------------------------------
"$BIN" --list >"$WORK/list.txt" || fail "--list exited non-zero"
[[ $(wc -l <"$WORK/list.txt") -ge 10 ]] || fail "--list shows fewer than 10 models"
grep -q '^plate_holes [^ ]' "$WORK/list.txt" || fail "--list lacks 'plate_holes <description>'"
grep -qv '^[a-z_0-9]* .' "$WORK/list.txt" && fail "--list has a line that is not 'name description'"
"$BIN" --help >"$WORK/help.txt" 2>&1 || fail "--help exited non-zero"
grep -q -- '--points' "$WORK/help.txt" || fail "--help does not document --points"
grep -q 'default' "$WORK/help.txt" || fail "--help does not show defaults"

# --- a binary cloud with noise and outliers ---------------------------------------------------
"$BIN" --model stepped_shaft --points 3000 --noise 0.001 --seed 5 --outliers 0.1 --uneven 0.5 \
  -o "$WORK/shaft.pcd" >"$WORK/out.txt" 2>&1 || { cat "$WORK/out.txt"; fail "generation failed"; }
[[ -f "$WORK/shaft.pcd" && -f "$WORK/shaft.json" ]] || fail "shaft.pcd or its default shaft.json missing"
header=$(head -c 600 "$WORK/shaft.pcd" | tr -d '\0' | sed -n '1,11p')
grep -qx 'FIELDS x y z normal_x normal_y normal_z label type' <<<"$header" || fail "wrong FIELDS: $header"
grep -qx 'SIZE 4 4 4 4 4 4 4 1' <<<"$header" || fail "wrong SIZE"
grep -qx 'TYPE F F F F F F U U' <<<"$header" || fail "wrong TYPE"
grep -qx 'POINTS 3300' <<<"$header" || fail "POINTS is not 3000 + 300 outliers"
grep -qx 'DATA binary' <<<"$header" || fail "not binary by default"

# The body against the JSON: per-label counts, types, unit normals, outlier codes.
python3 - "$WORK/shaft.pcd" "$WORK/shaft.json" <<'PY' || fail "PCD body and JSON disagree"
import json, math, struct, sys, collections
pcd, js = sys.argv[1], sys.argv[2]
doc = json.load(open(js))
assert doc["format"] == "hps_ground_truth" and doc["model"] == "stepped_shaft", doc["format"]
assert doc["n_points"] == 3300 and doc["n_outliers"] == 300 and doc["n_surface_points"] == 3000
assert doc["options"] == {"points": 3000, "noise": 0.001, "outliers": 0.1, "uneven_density": 0.5, "seed": 5}
types = {"plane": 0, "sphere": 1, "cylinder": 2, "cone": 3, "torus": 4}
data = open(pcd, "rb").read()
start = data.index(b"DATA binary\n") + len(b"DATA binary\n")
record = struct.Struct("<6fIB")
body = data[start:]
assert len(body) == 3300 * record.size, (len(body), record.size)
count = collections.Counter()
for i in range(3300):
    x, y, z, nx, ny, nz, label, t = record.unpack_from(body, i * record.size)
    if label == 4294967295:
        assert t == 255 and math.isnan(nx), (label, t, nx)
    else:
        p = doc["patches"][label]
        assert t == types[p["type"]] == p["type_code"], (label, t, p["type"])
        assert abs(math.sqrt(nx * nx + ny * ny + nz * nz) - 1) < 1e-5
    count[label] += 1
assert count[4294967295] == 300
for p in doc["patches"]:
    assert count[p["label"]] == p["n_points"], (p["label"], count[p["label"]], p["n_points"])
    assert len(p["coefficients"]) == {"plane": 4, "sphere": 4, "cylinder": 7, "cone": 7, "torus": 8}[p["type"]]
assert sum(p["n_points"] for p in doc["patches"]) == 3000
PY

# --- ASCII, an explicit JSON path, and determinism ------------------------------------------------
"$BIN" --model cup_socket --points 500 --seed 9 --ascii -o "$WORK/cup.pcd" --json "$WORK/cup_truth.json" \
  >/dev/null 2>&1 || fail "ASCII generation failed"
grep -qx 'DATA ascii' "$WORK/cup.pcd" || fail "--ascii did not write ASCII"
[[ -f "$WORK/cup_truth.json" && ! -f "$WORK/cup.json" ]] || fail "--json path not honoured"
[[ $(sed -n '/^DATA ascii$/,$p' "$WORK/cup.pcd" | tail -n +2 | wc -l) -eq 500 ]] || fail "ASCII body is not 500 lines"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d["patches"]) == 6' "$WORK/cup_truth.json" \
  || fail "cup JSON does not parse or has the wrong patches"
"$BIN" --model cup_socket --points 500 --seed 9 --ascii -o "$WORK/cup2.pcd" --json "$WORK/cup2.json" >/dev/null 2>&1
cmp -s "$WORK/cup.pcd" "$WORK/cup2.pcd" || fail "the same seed gave a different cloud"
"$BIN" --model cup_socket --points 500 --seed 10 --ascii -o "$WORK/cup3.pcd" >/dev/null 2>&1
cmp -s "$WORK/cup.pcd" "$WORK/cup3.pcd" && fail "another seed gave the same cloud"

# --- reading back -------------------------------------------------------------------------------
"$BIN" --inspect "$WORK/shaft.pcd" >"$WORK/inspect.txt" 2>&1 || fail "--inspect failed on a good file"
grep -q 'outliers: 300 points' "$WORK/inspect.txt" || fail "--inspect does not count the outliers"
grep -q 'label 4 (torus)' "$WORK/inspect.txt" || fail "--inspect does not show the fillet torus"
# --inspect reads both encodings back with the JSON's per-label counts (ASCII with NaN normals).
"$BIN" --model nozzle --points 800 --outliers 0.05 --ascii -o "$WORK/nozzle.pcd" >/dev/null 2>&1 \
  || fail "ASCII generation with outliers failed"
for cloud in shaft nozzle; do
  "$BIN" --inspect "$WORK/$cloud.pcd" >"$WORK/inspect_$cloud.txt" 2>&1 || fail "--inspect failed on $cloud.pcd"
  python3 - "$WORK/inspect_$cloud.txt" "$WORK/$cloud.json" <<'PY' || fail "--inspect of $cloud.pcd disagrees with its JSON"
import json, re, sys
text, doc = open(sys.argv[1]).read(), json.load(open(sys.argv[2]))
found = {int(m.group(1)): (m.group(2), int(m.group(3)))
         for m in re.finditer(r"label (\d+) \((\w+)\): (\d+) points", text)}
for p in doc["patches"]:
    if p["n_points"]:
        assert found[p["label"]] == (p["type"], p["n_points"]), (p["label"], found.get(p["label"]))
outliers = re.search(r"outliers: (\d+) points", text)
assert int(outliers.group(1)) == doc["n_outliers"], text
assert re.search(r": (\d+) points\]", text).group(1) == str(doc["n_points"])
PY
done
printf 'junk\n' >"$WORK/junk.pcd"
"$BIN" --inspect "$WORK/junk.pcd" >/dev/null 2>&1 && fail "--inspect accepted a junk file"
printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n' >"$WORK/xyz.pcd"
"$BIN" --inspect "$WORK/xyz.pcd" >/dev/null 2>"$WORK/err.txt" && fail "--inspect accepted a PCD without labels"
grep -q "missing field 'normal_x'" "$WORK/err.txt" || fail "no clear error for a missing field: $(cat "$WORK/err.txt")"
head -c 300 "$WORK/shaft.pcd" >"$WORK/truncated.pcd"
"$BIN" --inspect "$WORK/truncated.pcd" >/dev/null 2>&1 && fail "--inspect accepted a truncated file"

# --- bad arguments: non-zero exit, a one-line [hps_generate] error, no output left -------------------
expect_failure() {
  local what=$1
  shift
  rm -f "$WORK/bad.pcd" "$WORK/bad.json"
  if "$BIN" "$@" >/dev/null 2>"$WORK/err.txt"; then
    fail "$what: exited 0"
  fi
  grep -q '^\[hps_generate\] ' "$WORK/err.txt" || fail "$what: no '[hps_generate] ...' error: $(cat "$WORK/err.txt")"
  [[ $(grep -c '^\[hps_generate\]' "$WORK/err.txt") -eq 1 ]] || fail "$what: more than one error line"
  [[ ! -e "$WORK/bad.pcd" && ! -e "$WORK/bad.json" ]] || fail "$what: left an output file"
}
expect_failure "unknown model" --model no_such_part -o "$WORK/bad.pcd"
expect_failure "zero points" --model box --points 0 -o "$WORK/bad.pcd"
expect_failure "non-integer points" --model box --points 12.5 -o "$WORK/bad.pcd"
expect_failure "negative points" --model box --points -5 -o "$WORK/bad.pcd"
expect_failure "negative noise" --model box --noise -0.1 -o "$WORK/bad.pcd"
expect_failure "non-numeric noise" --model box --noise loud -o "$WORK/bad.pcd"
expect_failure "uneven beyond 1" --model box --uneven 2 -o "$WORK/bad.pcd"
expect_failure "negative outliers" --model box --outliers -1 -o "$WORK/bad.pcd"
expect_failure "missing -o" --model box
expect_failure "missing --model" -o "$WORK/bad.pcd"
expect_failure "-o without a value" --model box -o
expect_failure "unknown option" --model box --colour red -o "$WORK/bad.pcd"
expect_failure "unwritable cloud path" --model box -o "$WORK/no/such/dir/bad.pcd"
expect_failure "unwritable JSON path" --model box -o "$WORK/bad.pcd" --json "$WORK/no/such/dir/bad.json"
# A failed run must not clobber an existing cloud's directory with temporaries either.
compgen -G "$WORK/*.tmp.*" >/dev/null && fail "temporary files left behind: $(ls "$WORK")"

if [[ $FAILURES -ne 0 ]]; then
  echo "$FAILURES check(s) failed"
  exit 1
fi
echo "hps_generate: all checks passed"
