#!/usr/bin/env bash
# Smoke test of hps_eval_ceiling (ctest bench.ceiling_smoke): on a noise-free box both labellings
# from the ground truth must give the box back (the nearer primitive exactly: a point's own face
# is at distance 0; the nearest surface point to within the edges' ties), and with noise both
# must score below that and above chance.
# Usage: bash ceiling_smoke.sh <hps_eval_ceiling>
set -euo pipefail

TOOL=${1:?hps_eval_ceiling}
[[ -x "$TOOL" ]] || { echo "FAIL: $TOOL is not built"; exit 1; }

row() { # model points noise -> "nearest_primitive nearest_surface found"
  "$TOOL" --models "$1" --points "$2" --noise "$3" --dense 20 | awk -v m="$1" '$1 == m { print $3, $4, $5 }'
}

read -r prim surf found < <(row box 4000 0)
echo "box, clean: nearest primitive $prim, nearest surface $surf, found $found"
awk -v p="$prim" -v s="$surf" 'BEGIN { exit !(p == 1 && s >= 0.98 && s <= 1) }' ||
  { echo "FAIL: a clean box's ceilings should be 1.000 and >= 0.98"; exit 1; }

read -r prim surf found < <(row box 4000 0.004)
echo "box, 0.4 % noise: nearest primitive $prim, nearest surface $surf, found $found"
awk -v p="$prim" -v s="$surf" 'BEGIN { exit !(p > 0.5 && p < 1 && s > 0.5 && s < 1) }' ||
  { echo "FAIL: a noisy box's ceilings should lie in (0.5, 1)"; exit 1; }
echo "ok"
