#!/usr/bin/env bash
# Test of hps_viewer under Xvfb: screenshots of a generated plate with holes, read back with
# hps_png_stats (VTK's PNG reader), must show every segment in its colour (the front view and
# the view from the back together: back faces are hidden) with as many segments as
# hps_segment finds; the legend holds every colour; a selection walked to the root highlights
# the whole part; keys change the cut (the same segments as hps_segment with that cut), show
# the fitted shapes and the normals, and save the selection as a PCD; bad arguments, a bad
# input and a missing X display fail with their exit status and a one-line message. A saved
# result (hps_segment's labelled PCD, with its SEGMENTS.json or not) shows the saved segments
# in the saved colours, 'm' leaves them for a live cut, and saved files that do not match
# their cloud fail with exit status 2.
# Skipped (exit 0, "SKIP" printed) only when xvfb-run is not installed
# (scripts/install_deps.sh installs it).
# Usage (from ctest): bash hps_viewer.sh <lib dir> <build dir> <source dir>; HPS_BIN_DIR=<build>/apps
set -euo pipefail

BUILD_DIR=${2:?build dir}
BIN_DIR=$(cd "${HPS_BIN_DIR:-$BUILD_DIR/apps}" && pwd) # absolute: the viewer runs in $WORK
VIEWER=$BIN_DIR/hps_viewer
STATS=$BIN_DIR/hps_png_stats
SEG=$BIN_DIR/hps_segment
GEN=$BIN_DIR/hps_generate
for b in "$VIEWER" "$STATS" "$SEG" "$GEN"; do
  [[ -x "$b" ]] || { echo "FAIL: $b is not built"; exit 1; }
done
if ! command -v xvfb-run >/dev/null; then
  echo "SKIP: xvfb-run is not installed (apt-get install xvfb xauth, or scripts/install_deps.sh)"
  exit 0
fi
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
FAILURES=0

fail() {
  echo "FAIL: $*"
  FAILURES=$((FAILURES + 1))
}

# view STATUS NAME ARGS...: runs hps_viewer under Xvfb in $WORK, checks the exit status;
# output in $WORK/NAME.{out,err}
view() {
  local want=$1 name=$2
  shift 2
  local status=0
  (cd "$WORK" && xvfb-run -a -s "-screen 0 1280x1024x24" "$VIEWER" "$@") \
    >"$WORK/$name.out" 2>"$WORK/$name.err" || status=$?
  if [[ $status -ne $want ]]; then
    fail "$name: exit status $status, expected $want (args: $*)"
    sed 's/^/    /' "$WORK/$name.err" | head -5
    return 1
  fi
}

# printed NAME KEY: the value of the line "KEY: value" of the viewer's output
printed() { sed -n "s/^$2: //p" "$WORK/$1.out"; }

# stats NAME: hps_png_stats of $WORK/NAME.png into $WORK/NAME.stats
stats() { "$STATS" "$WORK/$1.png" >"$WORK/$1.stats"; }

# pixels STATS COLOUR: how many pixels of the colour (#rrggbb) the image has
pixels() { awk -v c="$2" '$1 == c { n = $2 } END { print n + 0 }' "$WORK/$1.stats"; }

# shown_colours COLOURS STATS...: the colours of the comma-separated list that at least 4
# pixels of one of the images have, one a line
shown_colours() {
  local list=$1
  shift
  local c s
  for c in ${list//,/ }; do
    for s in "$@"; do
      if [[ $(pixels "$s" "$c") -ge 4 ]]; then
        echo "$c"
        break
      fi
    done
  done
}

"$GEN" --model plate_holes --points 8000 -o "$WORK/plate.pcd" >/dev/null
"$SEG" "$WORK/plate.pcd" -o "$WORK/plate_seg.pcd" --json "$WORK/plate.json" --quiet
count_json() { python3 -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["segments"]))' "$1"; }
SEGMENTS=$(count_json "$WORK/plate.json")
[[ $SEGMENTS -ge 6 ]] || fail "hps_segment found $SEGMENTS segments on plate_holes (expected >= 6)"

# --- the segments, front and back, without text -------------------------------------------
view 0 front "$WORK/plate.pcd" --screenshot front.png --no-text --size 1024x800 || true
view 0 back "$WORK/plate.pcd" --screenshot back.png --no-text --size 1024x800 --turn 180 || true
if [[ -s "$WORK/front.png" && -s "$WORK/back.png" ]]; then
  [[ $(printed front segments) -eq $SEGMENTS ]] ||
    fail "viewer printed $(printed front segments) segments, hps_segment found $SEGMENTS"
  COLOURS=$(printed front "segment colours")
  [[ $(tr ',' '\n' <<<"$COLOURS" | sort -u | wc -l) -eq $SEGMENTS ]] ||
    fail "the segment colours are not $SEGMENTS distinct ones: $COLOURS"
  stats front
  stats back
  for s in front back; do
    grep -qx "size 1024 800" "$WORK/$s.stats" || fail "$s.png: $(head -1 "$WORK/$s.stats"), expected 1024x800"
    grep -qx "background #000000" "$WORK/$s.stats" || fail "$s.png: $(sed -n 2p "$WORK/$s.stats")"
    foreground=$(sed -n 's/^foreground //p' "$WORK/$s.stats")
    # not blank: the part covers at least 10 % of the picture
    [[ $foreground -ge $((1024 * 800 / 10)) ]] || fail "$s.png is nearly blank: $foreground foreground pixels"
  done
  shown=$(shown_colours "$COLOURS" front back | wc -l)
  [[ $shown -eq $SEGMENTS ]] ||
    fail "front and back show $shown of the $SEGMENTS segment colours ($COLOURS); missing: $(comm -23 <(tr ',' '\n' <<<"$COLOURS" | sort) <(shown_colours "$COLOURS" front back | sort) | tr '\n' ' ')"
  # one view alone cannot show the faces turned away from it
  [[ $(shown_colours "$COLOURS" front | wc -l) -lt $SEGMENTS ]] ||
    fail "the front view shows every segment: back faces are not hidden"
else
  fail "no screenshots written"
fi

# --- a scan seen from one side: the first view faces its normals, whichever way they point ---
for side in up down; do
  python3 - "$WORK/open_$side.pcd" "$side" <<'PY'
import math, sys
path, side = sys.argv[1], sys.argv[2]
nz = 1.0 if side == "up" else -1.0
pts = []
for i in range(60):
    for j in range(60):  # a gently curved open patch (z = 0.02 (x^2 + y^2)), normals one way
        x, y = i - 29.5, j - 29.5
        z = 0.002 * (x * x + y * y)
        n = (-0.004 * x * nz, -0.004 * y * nz, nz)
        l = math.sqrt(sum(c * c for c in n))
        pts.append((x, y, z) + tuple(c / l for c in n))
with open(path, "w") as f:
    f.write("VERSION .7\nFIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\n"
            "TYPE F F F F F F\nCOUNT 1 1 1 1 1 1\nWIDTH %d\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n" % (len(pts), len(pts)))
    for p in pts:
        f.write(" ".join("%.6f" % c for c in p) + "\n")
PY
  if view 0 "open_$side" "$WORK/open_$side.pcd" --screenshot "open_$side.png" --no-text --size 640x512; then
    stats "open_$side"
    foreground=$(sed -n 's/^foreground //p' "$WORK/open_$side.stats")
    [[ $foreground -ge $((640 * 512 / 10)) ]] ||
      fail "open_$side.png: the one-sided patch is hidden ($foreground foreground pixels)"
  fi
done

# --- the legend: every segment's colour in its text -----------------------------------------
if view 0 legend "$WORK/plate.pcd" --screenshot legend.png --size 1024x800; then
  stats legend
  [[ $(shown_colours "$COLOURS" legend | wc -l) -eq $SEGMENTS ]] ||
    fail "the legend view shows $(shown_colours "$COLOURS" legend | wc -l) of $SEGMENTS segment colours"
  [[ $(pixels legend '#ffffff') -gt 100 ]] || fail "legend.png: no white title text"
fi

# --- selection: a leaf's cluster, then the root --------------------------------------------
view 0 select0 "$WORK/plate.pcd" --screenshot select0.png --size 640x512 --select 100 --level -2 || true
view 0 select2 "$WORK/plate.pcd" --screenshot select2.png --size 640x512 --select 100 || true
view 0 root "$WORK/plate.pcd" --screenshot root.png --size 640x512 --select 100 --level 100000 || true
if [[ -s "$WORK/select0.png" && -s "$WORK/select2.png" && -s "$WORK/root.png" ]]; then
  s0=$(printed select0 "selected points")
  s2=$(printed select2 "selected points")
  sr=$(printed root "selected points")
  [[ $s0 -gt 0 && $s0 -lt $s2 && $s2 -lt $sr ]] ||
    fail "walking does not grow the selection: 2 steps down $s0, the start $s2, the root $sr points"
  [[ $sr -ge $((8000 * 95 / 100)) ]] || fail "the root selects $sr of 8000 points"
  grep -q "^Selected node .*after local refinement" "$WORK/select0.out" ||
    fail "no selection report: $(grep Selected "$WORK/select2.out")"
  stats root
  highlight=$(pixels root '#ffe600')
  foreground=$(sed -n 's/^foreground //p' "$WORK/root.stats")
  # the whole part is highlighted: most of its pixels are the highlight colour
  [[ $highlight -ge $((foreground / 2)) ]] ||
    fail "root.png: $highlight highlighted of $foreground foreground pixels"
  stats select0
  [[ $(pixels select0 '#ffe600') -lt $highlight ]] || fail "a leaf's cluster highlights as much as the root"
fi

# --- keys: the cut, shapes, normals, saving ------------------------------------------------
# 'm' goes from inlier_test to stop_at_first_violation: the segments of hps_segment with it
"$SEG" "$WORK/plate.pcd" -o "$WORK/plate_sfv.pcd" --json "$WORK/plate_sfv.json" --quiet \
  --cut stop_at_first_violation
SFV=$(count_json "$WORK/plate_sfv.json")
if view 0 key_m "$WORK/plate.pcd" --screenshot key_m.png --size 640x512 --keys m; then
  [[ $(printed key_m segments) -eq $SFV ]] ||
    fail "after 'm' the viewer shows $(printed key_m segments) segments, hps_segment --cut stop_at_first_violation $SFV"
  grep -q "Re-cutting (stop_at_first_violation, epsilon 0.01)" "$WORK/key_m.out" ||
    fail "no re-cut report after 'm': $(grep -i cut "$WORK/key_m.out" | head -3)"
fi
# '[' from 6 segments: a coarser cut, 5
"$SEG" "$WORK/plate.pcd" -o "$WORK/plate5.pcd" --json "$WORK/plate5.json" --quiet --segments 5
if view 0 coarser "$WORK/plate.pcd" --screenshot coarser.png --no-text --size 640x512 --segments 6 \
  --keys bracketleft; then
  [[ $(printed coarser segments) -eq $(count_json "$WORK/plate5.json") ]] ||
    fail "'[' from 6 segments gives $(printed coarser segments), hps_segment --segments 5 $(count_json "$WORK/plate5.json")"
  stats coarser
  # the picture is re-coloured: no colour of a segment beyond the new count
  extra=$(printed front "segment colours" | cut -d, -f$(($(printed coarser segments) + 1))-)
  for c in ${extra//,/ }; do
    [[ $(pixels coarser "$c") -eq 0 ]] || fail "coarser.png still shows $c (a segment of the finer cut)"
  done
fi
view 0 plain "$WORK/plate.pcd" --screenshot plain.png --no-text --size 640x512 || true
view 0 shapes "$WORK/plate.pcd" --screenshot shapes.png --no-text --size 640x512 --keys v || true
view 0 normals "$WORK/plate.pcd" --screenshot normals.png --no-text --size 640x512 --keys n || true
if [[ -s "$WORK/plain.png" && -s "$WORK/shapes.png" && -s "$WORK/normals.png" ]]; then
  stats plain
  stats shapes
  stats normals
  plain_colours=$(sed -n 's/^colours //p' "$WORK/plain.stats")
  shape_colours=$(sed -n 's/^colours //p' "$WORK/shapes.stats")
  # translucent shapes blend with the points and the background: many new colours
  [[ $shape_colours -ge $((plain_colours + 20)) ]] ||
    fail "'v' adds no shapes: $plain_colours colours without, $shape_colours with"
  [[ $(pixels normals '#cccccc') -gt 50 ]] || fail "'n' draws no (grey) normals"
fi
if view 0 save "$WORK/plate.pcd" --screenshot save.png --size 640x512 --select 100 --keys s; then
  if [[ -f "$WORK/selection_0.pcd" ]]; then
    saved=$(sed -n 's/^POINTS //p' "$WORK/selection_0.pcd")
    [[ $saved -eq $(printed save "selected points") ]] ||
      fail "selection_0.pcd has $saved points, the selection $(printed save "selected points")"
  else
    fail "'s' wrote no selection_0.pcd: $(ls "$WORK")"
  fi
fi

# --- a saved result: hps_segment's labelled PCD, with its SEGMENTS.json or not --------------
# Saved with --segments 5, which the viewer's own cut (inlier_test) does not give: the picture
# must show the 5 saved segments in hps_segment's rgb colours.
"$SEG" "$WORK/plate.pcd" -o "$WORK/saved.pcd" --json "$WORK/saved.json" --quiet --ascii --segments 5
SAVED=$(count_json "$WORK/saved.json")
# the rgb of each label in the ASCII PCD (x y z rgb label), label order; one rgb per label
SAVED_COLOURS=$(python3 -c '
import sys
rows = [l.split() for l in open(sys.argv[1]) if l[:1] in "-0123456789"]
colour = {}
for r in rows:
    if r[4] != "4294967295":
        colour.setdefault(int(r[4]), set()).add("#%06x" % int(r[3]))
assert all(len(c) == 1 for c in colour.values()), "a label with several colours"
print(",".join(colour[l].pop() for l in sorted(colour)))' "$WORK/saved.pcd")
[[ $(tr ',' '\n' <<<"$SAVED_COLOURS" | wc -l) -eq $SAVED ]] ||
  fail "saved.pcd has the colours $SAVED_COLOURS for $SAVED segments"
view 0 saved_front "$WORK/saved.pcd" --segments "$WORK/saved.json" --screenshot saved_front.png \
  --no-text --size 1024x800 || true
view 0 saved_back "$WORK/saved.pcd" --segments "$WORK/saved.json" --screenshot saved_back.png \
  --no-text --size 1024x800 --turn 180 || true
if [[ -s "$WORK/saved_front.png" && -s "$WORK/saved_back.png" ]]; then
  [[ $(printed saved_front segmentation) == saved && $(printed saved_front segments) -eq $SAVED ]] ||
    fail "the saved result shows the $(printed saved_front segmentation) segmentation, $(printed saved_front segments) segments (saved: $SAVED)"
  [[ $(printed saved_front "segment colours") == "$SAVED_COLOURS" ]] ||
    fail "segment colours $(printed saved_front "segment colours"), saved.pcd's rgb $SAVED_COLOURS"
  grep -q "^Showing the SAVED segmentation ($SAVED segments, types, sizes and RMS from saved.json)" \
    "$WORK/saved_front.out" || fail "stdout does not say the saved segmentation is shown"
  stats saved_front
  stats saved_back
  shown=$(shown_colours "$SAVED_COLOURS" saved_front saved_back | wc -l)
  [[ $shown -eq $SAVED ]] || fail "front and back show $shown of the $SAVED saved colours"
  # and no other colour: apart from the points' blended edges (each well under 1 % of the
  # part), every colour is the background or a saved one, and the saved ones cover the part
  for v in saved_front saved_back; do
    read -r others covered < <(awk -v list="$SAVED_COLOURS" '
      BEGIN { n = split(list, c, ","); for (i = 1; i <= n; i++) saved[c[i]] = 1 }
      /^foreground / { fg = $2 }
      /^#/ && $1 != "#000000" { if ($1 in saved) s += $2; else if ($2 >= fg / 100) o = o $1 "/" $2 "," }
      END { printf "%s %d\n", (o == "" ? "-" : o), 100 * s / fg }' "$WORK/$v.stats")
    [[ $others == - ]] || fail "$v.png shows colours that are no saved segment's: $others"
    [[ $covered -ge 90 ]] || fail "$v.png: the saved colours cover only $covered % of the part"
  done
fi
# without the JSON: the same segments and colours, types fitted here; the legend in the text view
if view 0 saved_nojson "$WORK/saved.pcd" --screenshot saved_nojson.png --size 1024x800; then
  [[ $(printed saved_nojson segments) -eq $SAVED &&
     $(printed saved_nojson "segment colours") == "$SAVED_COLOURS" ]] ||
    fail "without the JSON: $(printed saved_nojson segments) segments, colours $(printed saved_nojson "segment colours")"
  grep -q "types fitted here" "$WORK/saved_nojson.out" || fail "without the JSON the types are not fitted"
  stats saved_nojson
  [[ $(shown_colours "$SAVED_COLOURS" saved_nojson | wc -l) -eq $SAVED ]] ||
    fail "the saved legend shows $(shown_colours "$SAVED_COLOURS" saved_nojson | wc -l) of $SAVED colours"
fi
# 'm' leaves the saved segmentation for a live cut of the tree recomputed on saved.pcd: the
# segments of hps_segment on saved.pcd with that cut
"$SEG" "$WORK/saved.pcd" -o "$WORK/resaved.pcd" --json "$WORK/resaved.json" --quiet \
  --cut stop_at_first_violation
if view 0 saved_m "$WORK/saved.pcd" --screenshot saved_m.png --size 640x512 --keys m; then
  [[ $(printed saved_m segmentation) == live &&
     $(printed saved_m segments) -eq $(count_json "$WORK/resaved.json") ]] ||
    fail "after 'm' on the saved result: $(printed saved_m segmentation), $(printed saved_m segments) segments (hps_segment: $(count_json "$WORK/resaved.json"))"
  grep -q "^Leaving the saved segmentation" "$WORK/saved_m.out" || fail "'m' does not say it leaves the saved segmentation"
fi
# a selection walks the recomputed tree, starting inside the saved segment
if view 0 saved_select "$WORK/saved.pcd" --screenshot saved_select.png --size 640x512 --select 100 --level 1; then
  [[ $(printed saved_select "selected points") -gt 0 && $(printed saved_select segmentation) == saved ]] ||
    fail "no selection on the saved result: $(printed saved_select "selected points") points"
fi
# the generator's ground truth (label, no rgb) is not a saved result: segmented as before
[[ $(printed front segmentation) == live ]] || fail "plate.pcd (ground truth labels) is shown as $(printed front segmentation)"
# bad saved results, for the failures below
"$SEG" "$WORK/plate.pcd" -o "$WORK/other.pcd" --json "$WORK/other.json" --quiet --segments 6
python3 - "$WORK" <<'PY'
import json, sys
work = sys.argv[1]
d = json.load(open(work + "/saved.json"))
d["segments"][1]["n_points"] += 1
json.dump(d, open(work + "/count.json", "w"))
d = json.load(open(work + "/saved.json"))
d["input"]["points"] = 7999
json.dump(d, open(work + "/points.json", "w"))
open(work + "/corrupt.json", "w").write(open(work + "/saved.json").read()[:200])
lines = open(work + "/saved.pcd").read().split("\n")
header = lines.index("DATA ascii") + 1
lines[header] = "nan nan nan 0 " + lines[header].split()[4] # a labelled point without coordinates
open(work + "/nanlabel.pcd", "w").write("\n".join(lines))
lines = open(work + "/saved.pcd").read().split("\n")
lines[[i for i, l in enumerate(lines) if l.startswith("TYPE")][0]] = "TYPE F F F U F"
open(work + "/floatlabel.pcd", "w").write("\n".join(lines))
PY
awk '!/^[A-Z#]/ { print $1, $2, $3 }' "$WORK/saved.pcd" >"$WORK/plain.xyz"

# --- failures ------------------------------------------------------------------------------
# bad NAME STATUS PROBLEM ARGS...: exit STATUS, one stderr line containing PROBLEM
bad() {
  local name=$1 want=$2 problem=$3
  shift 3
  view "$want" "$name" "$@" || return 0
  [[ $(wc -l <"$WORK/$name.err") -eq 1 ]] || fail "$name: stderr is not one line: $(cat "$WORK/$name.err")"
  grep -qF -- "$problem" "$WORK/$name.err" || fail "$name: message lacks '$problem': $(cat "$WORK/$name.err")"
}
bad missing 2 "nothing.pcd" "$WORK/nothing.pcd" --screenshot x.png
bad option 1 "unknown option '--frobnicate'" "$WORK/plate.pcd" --frobnicate
bad jpeg 1 "name it .png" "$WORK/plate.pcd" --screenshot x.jpg
bad key 1 "'zz' is not a key" "$WORK/plate.pcd" --screenshot x.png --size 320x256 --keys v,zz
bad select 1 "has 8000 points" "$WORK/plate.pcd" --screenshot x.png --select 8000
bad level 1 "--level needs --select" "$WORK/plate.pcd" --screenshot x.png --level 2
bad saved_other 2 "other.json: has 6 segments, the labels of $WORK/saved.pcd 5" \
  "$WORK/saved.pcd" --segments "$WORK/other.json" --screenshot x.png
bad saved_count 2 "count.json: segment 1 has" "$WORK/saved.pcd" --segments "$WORK/count.json" --screenshot x.png
bad saved_points 2 "points.json: describes a cloud of 7999 points" "$WORK/saved.pcd" \
  --segments "$WORK/points.json" --screenshot x.png
bad saved_corrupt 2 "corrupt.json: not valid JSON" "$WORK/saved.pcd" --segments "$WORK/corrupt.json" --screenshot x.png
bad saved_missing 2 "nothing.json: no such file" "$WORK/saved.pcd" --segments "$WORK/nothing.json" --screenshot x.png
bad saved_nolabel 2 "has no label field" "$WORK/plain.xyz" --segments "$WORK/saved.json" --screenshot x.png
bad saved_nan 2 "point 0 has the label" "$WORK/nanlabel.pcd" --screenshot x.png
bad saved_float 2 "the label field is not one unsigned integer" "$WORK/floatlabel.pcd" --screenshot x.png
# no X display: a clear message, no abort from VTK
status=0
(cd "$WORK" && env -u DISPLAY "$VIEWER" "$WORK/plate.pcd" --screenshot nodisplay.png) \
  >"$WORK/nodisplay.out" 2>"$WORK/nodisplay.err" || status=$?
[[ $status -eq 4 ]] || fail "without DISPLAY: exit status $status, expected 4"
grep -q "cannot open a window: DISPLAY is not set" "$WORK/nodisplay.err" ||
  fail "without DISPLAY: $(cat "$WORK/nodisplay.err")"
[[ ! -e "$WORK/nodisplay.png" && ! -e "$WORK/x.png" ]] || fail "a failed run left a screenshot"

if [[ $FAILURES -gt 0 ]]; then
  echo "$FAILURES check(s) failed"
  exit 1
fi
echo "hps_viewer: all checks passed ($SEGMENTS segments)"
