#!/usr/bin/env bash
# Crash and stop test of hps_node: a watching node (not --once) gets clouds renamed into its
# directory and is killed with SIGKILL while it holds one (its first output written, the others
# not: --debug-delay-ms widens that window); a temporary such a kill can leave is added. A
# restart with --once must process every input exactly once: all in done/, none left in
# processing/, no temporaries in out/, every output complete and valid, one done record per
# input over both runs. Then SIGTERM while a job runs: the job finishes, the node exits 0;
# and SIGINT while idle exits 0 at once; SIGTERM in the middle of a stdin cloud finishes it.
# Usage (from ctest): bash hps_node_restart.sh <lib dir> <build dir> <source dir>; HPS_BIN_DIR=<build>/apps
set -euo pipefail

BUILD_DIR=${2:?build dir}
BIN_DIR=${HPS_BIN_DIR:-$BUILD_DIR/apps}
NODE=$BIN_DIR/hps_node
GEN=$BIN_DIR/hps_generate
for b in "$NODE" "$GEN"; do
  [[ -x "$b" ]] || { echo "FAIL: $b is not built"; exit 1; }
done
WORK=$(mktemp -d)
NODE_PID=
cleanup() {
  [[ -n $NODE_PID ]] && kill -9 "$NODE_PID" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
FAILURES=0
fail() {
  echo "FAIL: $*"
  FAILURES=$((FAILURES + 1))
}

# wait_for SECONDS TEST...: polls TEST every 0.05 s; false on timeout
wait_for() {
  local deadline=$((SECONDS + $1))
  shift
  until "$@"; do
    ((SECONDS < deadline)) || return 1
    sleep 0.05
  done
}
has_files() { [[ -n $(ls -A "$1" 2>/dev/null) ]]; }
alive() { kill -0 "$NODE_PID" 2>/dev/null; }
not_alive() { ! alive; }

IN=$WORK/in
OUT=$WORK/out
mkdir -p "$IN" "$WORK/gen"
for seed in 1 2 3 4; do
  "$GEN" --model box --points 6000 --seed $seed -o "$WORK/gen/part$seed.pcd" >/dev/null 2>&1 ||
    fail "hps_generate seed $seed"
done
cat >"$WORK/node.yaml" <<EOF
input:
  poll_interval: 0.1
  settle_time: 2      # hidden files are never taken; renamed ones at once
segmentation:
  threads: 2
EOF

# --- kill -9 while a cloud is held ------------------------------------------------------------
"$NODE" --config "$WORK/node.yaml" --input-dir "$IN" --output-dir "$OUT" --debug-delay-ms 2500 \
  >"$WORK/run1.jsonl" 2>"$WORK/run1.log" &
NODE_PID=$!
wait_for 20 test -d "$IN/processing" || fail "the node did not start: $(cat "$WORK/run1.log")"
for seed in 1 2 3; do # handed over the safe way: written beside, renamed into place
  cp "$WORK/gen/part$seed.pcd" "$IN/.part$seed.pcd.incoming"
  mv "$IN/.part$seed.pcd.incoming" "$IN/part$seed.pcd"
done
# The moment: an input in processing/ and its first output (the labelled cloud) written.
held_with_output() {
  local f
  for f in "$IN"/processing/*.pcd; do
    [[ -e $f ]] || return 1
    [[ -e "$OUT/$(basename "$f" .pcd).labelled.pcd" ]] && return 0
  done
  return 1
}
wait_for 120 held_with_output || fail "the node never held an input with an output written"
kill -9 "$NODE_PID"
wait "$NODE_PID" 2>/dev/null || true
NODE_PID=
held=$(ls "$IN/processing")
[[ $(echo "$held" | wc -w) -eq 1 ]] || fail "processing/ after the kill: '$held'"
held_name=$(basename "$held" .pcd)
[[ ! -e "$OUT/$held_name.segments.json" ]] || fail "the held input already had all its outputs"
# What a kill in the middle of a write leaves (writeFileAtomically's temporary name).
echo "half" >"$OUT/$held_name.segments.json.tmp.123.456.0"
echo "half" >"$OUT/part9.labelled.pcd.tmp.1.2.3"

# --- the restart --------------------------------------------------------------------------
cp "$WORK/gen/part4.pcd" "$IN/part4.pcd" # arrived while the node was down
status=0
"$NODE" --config "$WORK/node.yaml" --input-dir "$IN" --output-dir "$OUT" --once \
  >"$WORK/run2.jsonl" 2>"$WORK/run2.log" || status=$?
[[ $status -eq 0 ]] || { fail "restart: exit status $status"; tail -5 "$WORK/run2.log"; }
grep -q "left in .*processing.* by an earlier run" "$WORK/run2.log" || fail "the restart did not say it recovers"
grep -q "removed .*tmp.123.456.0" "$WORK/run2.log" || fail "the restart did not report the removed temporary"

python3 - "$WORK/run1.jsonl" "$WORK/run2.jsonl" "$IN" "$OUT" "$held_name" <<'EOF' || fail "after the restart (above)"
import json, os, sys
run1, run2, IN, OUT, held = sys.argv[1:]
names = ['part1', 'part2', 'part3', 'part4']
problems = []
records = [json.loads(l) for l in open(run1)] + [json.loads(l) for l in open(run2)]
done = sorted(r['name'] for r in records if r['status'] == 'done')
if done != names:
    problems.append('done records over both runs: %s (each input exactly once)' % done)
recovered = [r['name'] for r in records if r.get('recovered')]
if recovered != [held]:
    problems.append('recovered: %s, expected [%s]' % (recovered, held))
if sorted(os.listdir(os.path.join(IN, 'done'))) != [n + '.pcd' for n in names]:
    problems.append('done/: %s' % os.listdir(os.path.join(IN, 'done')))
for d in ('processing', 'failed'):
    if os.listdir(os.path.join(IN, d)):
        problems.append('%s/ is not empty: %s' % (d, os.listdir(os.path.join(IN, d))))
inputs_left = [f for f in os.listdir(IN) if f.endswith('.pcd')]
if inputs_left:
    problems.append('inputs left: %s' % inputs_left)
out = sorted(os.listdir(OUT))
expected = sorted(['.hps_node.lock'] + [n + s for n in names for s in ('.labelled.pcd', '.segments.json')])
if out != expected:
    problems.append('out/: %s' % out)
for n in names:
    with open(os.path.join(OUT, n + '.labelled.pcd'), 'rb') as f:
        data = f.read()
    head = data[:data.index(b'DATA binary\n') + 12]
    if b'FIELDS x y z rgb label' not in head or b'POINTS 6000' not in head:
        problems.append('%s: labelled PCD header' % n)
    if len(data) != len(head) + 6000 * 20:
        problems.append('%s: labelled PCD of %d bytes' % (n, len(data)))
    seg = json.load(open(os.path.join(OUT, n + '.segments.json')))
    if seg['format'] != 'hps_segments' or len(seg['segments']) < 6:
        problems.append('%s: SEGMENTS.json' % n)
for p in problems:
    print('    ' + p)
sys.exit(1 if problems else 0)
EOF

# --- SIGTERM during a job -----------------------------------------------------------------
"$NODE" --config "$WORK/node.yaml" --input-dir "$IN" --output-dir "$OUT" --debug-delay-ms 1000 \
  >"$WORK/run3.jsonl" 2>"$WORK/run3.log" &
NODE_PID=$!
sleep 0.5
cp "$WORK/gen/part1.pcd" "$IN/.term.incoming"
mv "$IN/.term.incoming" "$IN/term.pcd"
wait_for 30 test -e "$IN/processing/term.pcd" || fail "the node did not take term.pcd"
kill -TERM "$NODE_PID"
status=0
wait "$NODE_PID" || status=$?
NODE_PID=
[[ $status -eq 0 ]] || fail "SIGTERM during a job: exit status $status"
[[ -e "$IN/done/term.pcd" && ! -e "$IN/processing/term.pcd" ]] || fail "SIGTERM: the job was not finished"
[[ -s "$OUT/term.segments.json" ]] && python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$OUT/term.segments.json" ||
  fail "SIGTERM: no valid SEGMENTS.json"
[[ $(grep -c '"status":"done"' "$WORK/run3.jsonl") -eq 1 ]] || fail "SIGTERM: records $(cat "$WORK/run3.jsonl")"
grep -q "stopped on SIGTERM" "$WORK/run3.log" || fail "SIGTERM: not in the log: $(tail -3 "$WORK/run3.log")"

# --- SIGINT while idle ----------------------------------------------------------------------
"$NODE" --config "$WORK/node.yaml" --input-dir "$IN" --output-dir "$OUT" >/dev/null 2>"$WORK/run4.log" &
NODE_PID=$!
wait_for 20 grep -q watching "$WORK/run4.log" || fail "the node did not start"
kill -INT "$NODE_PID"
wait_for 60 not_alive || fail "SIGINT while idle: still running after 60 s (a hang)"
status=0
wait "$NODE_PID" || status=$?
NODE_PID=
[[ $status -eq 0 ]] || fail "SIGINT while idle: exit status $status"

# --- SIGTERM in the middle of a stdin cloud: the cloud is read to its end and processed -------
mkfifo "$WORK/stdin.fifo"
"$NODE" --stdin --output-dir "$WORK/out_stdin" <"$WORK/stdin.fifo" >"$WORK/run5.jsonl" 2>"$WORK/run5.log" &
NODE_PID=$!
exec 7>"$WORK/stdin.fifo"
head -c 1000 "$WORK/gen/part1.pcd" >&7
# The node has read those bytes when its staging file holds them.
staged() { [[ $(stat -c %s "$WORK/out_stdin/.hps_node_stdin.pcd" 2>/dev/null || echo 0) -eq 1000 ]]; }
wait_for 30 staged || fail "stdin: the node did not read the first bytes"
kill -TERM "$NODE_PID"
tail -c +1001 "$WORK/gen/part1.pcd" >&7 || fail "stdin: the node stopped reading in the middle of a cloud"
exec 7>&- # more clouds could follow; the node must stop after this one anyway
status=0
wait "$NODE_PID" || status=$?
NODE_PID=
[[ $status -eq 0 ]] || fail "SIGTERM during a stdin cloud: exit status $status"
[[ $(grep -c '"name":"stdin_000001","status":"done"' "$WORK/run5.jsonl") -eq 1 ]] ||
  fail "SIGTERM during a stdin cloud: records $(cat "$WORK/run5.jsonl")"
[[ -s "$WORK/out_stdin/stdin_000001.segments.json" ]] || fail "SIGTERM during a stdin cloud: no SEGMENTS.json"

if [[ $FAILURES -ne 0 ]]; then
  echo "$FAILURES failure(s)"
  exit 1
fi
echo "hps_node_restart: all checks passed"
