#!/usr/bin/env bash
# Smoke test of the speed suite (ctest bench.speed_smoke): hps_bench_speed once at 10k points
# writes a CSV with the documented columns and plausible values. No time is asserted (the
# machines are shared); only that the run finished and its figures are consistent.
# Usage: bash speed_smoke.sh <hps_bench_speed>
set -euo pipefail

BENCH=${1:?hps_bench_speed}
[[ -x "$BENCH" ]] || { echo "FAIL: $BENCH is not built"; exit 1; }
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

"$BENCH" --sizes 10000 --runs 1 --warmup 0 --threads 2 --csv "$WORK/speed.csv" >"$WORK/log.txt" 2>&1 ||
  { cat "$WORK/log.txt"; echo "FAIL: hps_bench_speed exited non-zero"; exit 1; }

expected="model,noise,mode,points,threads,runs,status,read_s,knn_s,normals_s,orientation_s,curvatures_s,weights_s,primitive_normals_s,clustering_s,cut_s,refinement_s,fitting_s,write_s,other_s,wall_s,wall_min_s,wall_max_s,cpu_s,peak_rss_bytes,bytes_per_point,segments,load_1min"
header=$(head -n1 "$WORK/speed.csv")
[[ "$header" == "$expected" ]] || { echo "FAIL: header is '$header'"; exit 1; }
[[ $(wc -l <"$WORK/speed.csv") -eq 2 ]] || { echo "FAIL: expected one row"; cat "$WORK/speed.csv"; exit 1; }

# Field checks by column name: status ok, 10000 points, every stage time >= 0, their sum at
# most the wall time (plus rounding), CPU time and peak memory positive, at least 2 segments.
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
{
  bad = ""
  if ($col["status"] != "ok") bad = bad " status=" $col["status"]
  if ($col["points"] != 10000) bad = bad " points=" $col["points"]
  split("read_s knn_s normals_s orientation_s curvatures_s weights_s primitive_normals_s clustering_s cut_s refinement_s fitting_s write_s", stages, " ")
  sum = 0
  for (s in stages) {
    v = $col[stages[s]]
    if (v == "" || v < 0) bad = bad " " stages[s] "=" v
    sum += v
  }
  if (!($col["wall_s"] > 0) || sum > $col["wall_s"] + 0.01) bad = bad " wall_s=" $col["wall_s"] " stages=" sum
  if (!($col["cpu_s"] > 0)) bad = bad " cpu_s=" $col["cpu_s"]
  if (!($col["peak_rss_bytes"] > 1000000)) bad = bad " peak_rss_bytes=" $col["peak_rss_bytes"]
  if (!($col["segments"] >= 2)) bad = bad " segments=" $col["segments"]
  if (bad != "") { print "FAIL:" bad; exit 1 }
}' "$WORK/speed.csv"
echo "PASS: $(tail -n1 "$WORK/speed.csv")"
