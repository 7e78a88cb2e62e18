#!/usr/bin/env bash
# Command-line test of hps_node: a directory of good clouds (generated boxes, one as ASCII XYZ,
# and a cube as an OFF mesh, sampled) and bad files (empty, truncated, NaN-only, 3 points,
# wrong fields, unreadable, a truncated mesh) processed with
# --once: every good file has valid outputs (PCD header, JSON parsed with python3) and moves
# to done/, every bad one moves to failed/ with its reason, one JSON line per input on stdout
# and nothing else there, exit 0. Also: the command line over the config file, --print-config,
# stdin input, and bad arguments and configs (exit 1, one line).
# Usage (from ctest): bash hps_node.sh <lib dir> <build dir> <source dir>; HPS_BIN_DIR=<build>/apps
set -euo pipefail

BUILD_DIR=${2:?build dir}
SOURCE_DIR=${3:?source dir}
BIN_DIR=${HPS_BIN_DIR:-$BUILD_DIR/apps}
NODE=$BIN_DIR/hps_node
GEN=$BIN_DIR/hps_generate
for b in "$NODE" "$GEN"; do
  [[ -x "$b" ]] || { echo "FAIL: $b is not built"; exit 1; }
done
WORK=$(mktemp -d)
trap 'chmod -R u+rwx "$WORK" 2>/dev/null; rm -rf "$WORK"' EXIT
FAILURES=0
fail() {
  echo "FAIL: $*"
  FAILURES=$((FAILURES + 1))
}

# --- inputs ---------------------------------------------------------------------------------
IN=$WORK/in
OUT=$WORK/out
mkdir -p "$IN" "$WORK/gen"
for seed in 1 2; do
  "$GEN" --model box --points 6000 --seed $seed -o "$WORK/gen/box$seed.pcd" >/dev/null 2>&1 ||
    fail "hps_generate seed $seed"
done
cp "$WORK/gen/box1.pcd" "$WORK/gen/box2.pcd" "$IN/"
# The third good input: the second box as x y z text.
python3 - "$WORK/gen/box2.pcd" "$IN/box_text.xyz" <<'EOF'
import struct, sys
data = open(sys.argv[1], 'rb').read()
end = data.index(b'DATA binary\n') + len(b'DATA binary\n')
header = dict(l.split(' ', 1) for l in data[:end].decode().splitlines() if not l.startswith('#'))
fields, sizes = header['FIELDS'].split(), [int(s) for s in header['SIZE'].split()]
n, step = int(header['POINTS']), sum(sizes)
x = fields.index('x')
with open(sys.argv[2], 'w') as out:
    for i in range(n):
        out.write('%.6f %.6f %.6f\n' % struct.unpack_from('<fff', data, end + i * step + sum(sizes[:x])))
EOF
# The fourth: a cube as an OFF mesh, sampled (input.mesh_points below: 6,000 points).
printf 'OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n' >"$IN/cube.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' >"$IN/short_mesh.off"
: >"$IN/empty.pcd"
head -c 20000 "$WORK/gen/box1.pcd" >"$IN/truncated.pcd"
printf 'VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\nnan nan nan\nnan nan nan\nnan nan nan\n' >"$IN/nan_only.pcd"
printf '0 0 0\n1 0 0\n0 1 0\n' >"$IN/three.xyz"
printf 'VERSION .7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n' >"$IN/wrong_fields.pcd"
ln -s "$WORK/nowhere.pcd" "$IN/unreadable.pcd" # dangling: unreadable even for root
GOOD="box1 box2 box_text cube"
BAD="empty truncated nan_only three wrong_fields unreadable short_mesh"
if [[ $(id -u) -ne 0 ]]; then # permissions do not stop root
  cp "$WORK/gen/box1.pcd" "$IN/no_permission.pcd"
  chmod 000 "$IN/no_permission.pcd"
  BAD="$BAD no_permission"
fi
echo "not a cloud" >"$IN/notes.md"
mkdir "$IN/folder.pcd" # a directory that matches: ignored

# The config names other directories: the command line wins.
cat >"$WORK/node.yaml" <<EOF
input:
  directory: $WORK/not_this_one
  poll_interval: 0.1
  settle_time: 0
  mesh_points: 6000
output:
  directory: $WORK/nor_this_one
  tree_json: true
segmentation:
  threads: 2
EOF

# --- the run --------------------------------------------------------------------------------
status=0
"$NODE" --config "$WORK/node.yaml" --input-dir "$IN" --output-dir "$OUT" --once \
  >"$WORK/records.jsonl" 2>"$WORK/log" || status=$?
[[ $status -eq 0 ]] || { fail "exit status $status"; sed 's/^/    /' "$WORK/log" | tail -20; }
[[ ! -e "$WORK/not_this_one" && ! -e "$WORK/nor_this_one" ]] || fail "the config's directories were used"
grep -q "^\[hps_node\] " "$WORK/log" || fail "no log on stderr"

python3 - "$WORK/records.jsonl" "$IN" "$OUT" "$GOOD" "$BAD" <<'EOF' || fail "records or outputs (above)"
import json, os, sys
records_path, IN, OUT, good, bad = sys.argv[1:]
good, bad = good.split(), bad.split()
problems = []
lines = open(records_path).read().splitlines()
records = []
for line in lines:
    try:
        records.append(json.loads(line))
    except ValueError:
        problems.append('stdout line is not JSON: %r' % line[:80])
names = sorted(r['name'] for r in records)
if names != sorted(good + bad):
    problems.append('one record per input expected, got %s' % names)
reasons = {'empty': 'empty', 'truncated': 'truncated', 'nan_only': 'finite',
           'three': 'only 3 points', 'wrong_fields': 'x', 'unreadable': 'no such file',
           'no_permission': 'cannot', 'short_mesh': 'ends before vertex 3 of 3'}
by_name = {r['name']: r for r in records}

def pcd_header(path):
    with open(path, 'rb') as f:
        head = f.read(1000)
    lines = head[:head.index(b'DATA')].decode().splitlines()
    return dict(l.split(' ', 1) for l in lines if not l.startswith('#'))

for name in good:
    r = by_name.get(name)
    if not r:
        continue
    if r['status'] != 'done':
        problems.append('%s: %s' % (name, r))
        continue
    for key in ('input', 'points', 'segments', 'timings', 'outputs', 'moved_to'):
        if key not in r:
            problems.append('%s: no %s' % (name, key))
    if r['points'] != 6000:
        problems.append('%s: %s points' % (name, r['points']))
    for stage in ('load', 'knn', 'normals', 'clustering', 'cut', 'refinement', 'fitting', 'write', 'total'):
        if not isinstance(r['timings'].get(stage), (int, float)):
            problems.append('%s: no timing %s' % (name, stage))
    outputs = r['outputs']
    if set(outputs) != {'labelled_cloud', 'segments_json', 'tree_json'}:
        problems.append('%s: outputs %s' % (name, outputs))
        continue
    h = pcd_header(outputs['labelled_cloud'])
    if h.get('FIELDS') != 'x y z rgb label' or h.get('POINTS') != '6000' or h.get('TYPE') != 'F F F F U':
        problems.append('%s: labelled PCD header %s' % (name, h))
    seg = json.load(open(outputs['segments_json']))
    if seg.get('format') != 'hps_segments' or len(seg['segments']) != r['segments']:
        problems.append('%s: SEGMENTS.json does not match the record' % name)
    if r['segments'] < 6:
        problems.append('%s: a box in %d segments' % (name, r['segments']))
    tree = json.load(open(outputs['tree_json']))
    if tree.get('format') != 'hps_cluster_tree' or tree['points'] != 6000:
        problems.append('%s: tree JSON' % name)
    if not os.path.isfile(os.path.join(IN, 'done', os.path.basename(r['input']))):
        problems.append('%s: not in done/' % name)
    if r['moved_to'] != os.path.join(IN, 'done', os.path.basename(r['input'])):
        problems.append('%s: moved_to %s' % (name, r['moved_to']))
for name in bad:
    r = by_name.get(name)
    if not r:
        continue
    if r['status'] != 'failed' or 'error' not in r or 'stage' not in r:
        problems.append('%s: %s' % (name, r))
        continue
    if reasons[name] not in r['error']:
        problems.append('%s: reason %r lacks %r' % (name, r['error'], reasons[name]))
    base = os.path.basename(r['input'])
    if r['moved_to'] != os.path.join(IN, 'failed', base) or not os.path.lexists(r['moved_to']):
        problems.append('%s: not moved to failed/: %s' % (name, r.get('moved_to')))
    error_file = os.path.join(IN, 'failed', base + '.error.json')
    if r.get('error_file') != error_file:
        problems.append('%s: error_file %s' % (name, r.get('error_file')))
    elif json.load(open(error_file)).get('error') != r['error']:
        problems.append('%s: the error file does not say the same' % name)
    for suffix in ('.labelled.pcd', '.segments.json', '.tree.json'):
        if os.path.exists(os.path.join(OUT, name + suffix)):
            problems.append('%s: an output of a failed input' % name)
left = sorted(os.listdir(IN))
if left != ['.hps_node.lock', 'done', 'failed', 'folder.pcd', 'notes.md', 'processing']:
    problems.append('left in the input directory: %s' % left)
if os.listdir(os.path.join(IN, 'processing')):
    problems.append('processing/ is not empty')
if any('.tmp.' in f for f in os.listdir(OUT)):
    problems.append('temporaries in the output directory: %s' % os.listdir(OUT))
for p in problems:
    print('    ' + p)
sys.exit(1 if problems else 0)
EOF

# A second --once finds nothing to do.
status=0
"$NODE" --input-dir "$IN" --output-dir "$OUT" --once >"$WORK/again.jsonl" 2>"$WORK/again.log" || status=$?
[[ $status -eq 0 && ! -s "$WORK/again.jsonl" ]] || fail "a second run: status $status, $(wc -l <"$WORK/again.jsonl") records"

# --- stdin ----------------------------------------------------------------------------------
status=0
cat "$WORK/gen/box1.pcd" "$IN/failed/nan_only.pcd" "$WORK/gen/box2.pcd" |
  "$NODE" --stdin --output-dir "$WORK/out_stdin" --quiet >"$WORK/stdin.jsonl" 2>"$WORK/stdin.log" || status=$?
[[ $status -eq 0 ]] || fail "stdin: exit status $status: $(cat "$WORK/stdin.log")"
python3 - "$WORK/stdin.jsonl" "$WORK/out_stdin" <<'EOF' || fail "stdin records (above)"
import json, os, sys
records = [json.loads(l) for l in open(sys.argv[1])]
out = sys.argv[2]
got = [(r['name'], r['status']) for r in records]
want = [('stdin_000001', 'done'), ('stdin_000002', 'failed'), ('stdin_000003', 'done')]
problems = [] if got == want else ['records %s' % got]
for name in ('stdin_000001', 'stdin_000003'):
    for suffix in ('.labelled.pcd', '.segments.json'):
        if not os.path.isfile(os.path.join(out, name + suffix)):
            problems.append('no ' + name + suffix)
if sorted(os.listdir(os.path.join(out, 'failed'))) != ['stdin_000002.pcd', 'stdin_000002.pcd.error.json']:
    problems.append('failed/: %s' % os.listdir(os.path.join(out, 'failed')))
for p in problems:
    print('    ' + p)
sys.exit(1 if problems else 0)
EOF

# --- the command line -----------------------------------------------------------------------
"$NODE" --help >"$WORK/help.out" 2>&1 || fail "--help failed"
for option in --config --input-dir --output-dir --once --stdin --print-config --debug-delay-ms; do
  grep -q -- "$option" "$WORK/help.out" || fail "--help does not document $option"
done
"$NODE" --config "$SOURCE_DIR/config/node.yaml" --output-dir "$WORK/o" --print-config >"$WORK/print.yaml" ||
  fail "--print-config failed"
grep -q "directory: \"$WORK/o\"" "$WORK/print.yaml" || fail "--print-config lacks the overridden output directory"
cp "$WORK/print.yaml" "$WORK/reread.yaml"
"$NODE" --config "$WORK/reread.yaml" --print-config | cmp -s - "$WORK/print.yaml" ||
  fail "--print-config does not read back to itself"

# bad_usage NAME PROBLEM ARGS...: exit 1 with one line on stderr holding PROBLEM, nothing on stdout
bad_usage() {
  local name=$1 problem=$2 status=0
  shift 2
  "$NODE" "$@" >"$WORK/$name.out" 2>"$WORK/$name.err" || status=$?
  [[ $status -eq 1 ]] || { fail "$name: exit status $status, expected 1"; return 0; }
  [[ $(wc -l <"$WORK/$name.err") -eq 1 ]] || fail "$name: stderr is not one line: $(cat "$WORK/$name.err")"
  grep -qF -- "$problem" "$WORK/$name.err" || fail "$name: message lacks '$problem': $(cat "$WORK/$name.err")"
  [[ ! -s "$WORK/$name.out" ]] || fail "$name: wrote to stdout"
}
printf 'input:\n  directory: in\n  pol_interval: 1\n' >"$WORK/typo.yaml"
printf 'segmentation:\n  k_graph: 10\n  cut: sideways\n' >"$WORK/badseg.yaml"
bad_usage typo "typo.yaml: line 3: unknown key 'input.pol_interval'" --config "$WORK/typo.yaml"
bad_usage badseg "badseg.yaml: line 3" --config "$WORK/badseg.yaml" --input-dir "$IN" --output-dir "$OUT"
bad_usage noconfig "no such file" --config "$WORK/missing.yaml"
bad_usage noinput "no input directory" --output-dir "$OUT"
bad_usage nooutput "no output directory" --input-dir "$IN"
bad_usage samedir "is the input directory" --input-dir "$IN" --output-dir "$IN/"
bad_usage unknown "unknown option '--watch'" --watch "$IN"
bad_usage twice "given twice" --once --once
bad_usage novalue "needs a value" --input-dir
bad_usage delay "--debug-delay-ms" --input-dir "$IN" --output-dir "$OUT" --debug-delay-ms soon
bad_usage both "contradict" --stdin --input-dir "$IN" --output-dir "$OUT"
status=0
"$NODE" --input-dir "$WORK/missing_dir" --output-dir "$OUT" --once >/dev/null 2>"$WORK/missing.err" || status=$?
[[ $status -eq 2 ]] || fail "a missing input directory: exit status $status, expected 2"
grep -q "no such directory" "$WORK/missing.err" || fail "a missing input directory: $(cat "$WORK/missing.err")"

if [[ $FAILURES -ne 0 ]]; then
  echo "$FAILURES failure(s)"
  exit 1
fi
echo "hps_node: all checks passed"
