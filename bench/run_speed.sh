#!/bin/sh
# The speed suite of docs/SPEED.md: builds hps_segment and the benchmarks in Release (the
# project's default build, as a user builds it), times hps_segment end to end on generated
# parts of 10k to 2.2M points, and writes bench/results/speed.csv and docs/images/speed.png.
#
#   bench/run_speed.sh                 # the whole suite (about 10 minutes on 2 cores)
#   bench/run_speed.sh --plot-only     # redraw the plot from the committed CSV
#   bench/run_speed.sh --knn           # also the k-NN micro-benchmark: bench/results/knn.csv
#
# Settings (environment): HPS_SPEED_BUILD (build directory, default build-speed),
# HPS_SPEED_SIZES, HPS_SPEED_RUNS (one count, or one per size), HPS_SPEED_MODEL,
# HPS_SPEED_THREADS (0: all cores), HPS_SPEED_REFERENCE_MAX (largest size also run with the
# reference Algorithm 1; 0: none), HPS_SPEED_CSV, HPS_SPEED_PNG.
set -eu

repo=$(cd "$(dirname "$0")/.." && pwd)
build=${HPS_SPEED_BUILD:-$repo/build-speed}
sizes=${HPS_SPEED_SIZES:-10000,100000,300000,1000000,2200000}
runs=${HPS_SPEED_RUNS:-5,5,3,3,3}
model=${HPS_SPEED_MODEL:-stepped_shaft}
threads=${HPS_SPEED_THREADS:-0}
reference_max=${HPS_SPEED_REFERENCE_MAX:-10000}
csv=${HPS_SPEED_CSV:-$repo/bench/results/speed.csv}
png=${HPS_SPEED_PNG:-$repo/docs/images/speed.png}

plot_only=no
knn=no
for arg in "$@"; do
  case $arg in
  --plot-only) plot_only=yes ;;
  --knn) knn=yes ;;
  -h | --help)
    sed -n '2,15p' "$0"
    exit 0
    ;;
  *)
    echo "run_speed.sh: unknown option $arg (see --help)" >&2
    exit 1
    ;;
  esac
done

cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" --target hps_segment hps_bench_speed hps_bench_knn \
  hps_bench_plot

if [ "$plot_only" = no ]; then
  echo "== machine"
  uname -srm
  grep -m1 'model name' /proc/cpuinfo || true
  echo "cores: $(nproc), memory: $(free -g | awk '/^Mem:/ {print $2}') GiB, load: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "== end-to-end speed"
  mkdir -p "$(dirname "$csv")"
  "$build/bench/hps_bench_speed" --sizes "$sizes" --runs "$runs" --model "$model" \
    --threads "$threads" --reference-max "$reference_max" --csv "$csv.partial"
  mv "$csv.partial" "$csv"
  if [ "$knn" = yes ]; then
    echo "== k-NN micro-benchmark"
    "$build/bench/hps_bench_knn" --points 1000000 --model "$model" --k 20 --threads 2 \
      --runs 3 --csv "$(dirname "$csv")/knn.csv"
  fi
fi

echo "== plot"
mkdir -p "$(dirname "$png")"
# The chart renders with OpenGL: without a display, in a virtual X server.
if [ -n "${DISPLAY:-}" ]; then
  "$build/bench/hps_bench_plot" --csv "$csv" --png "$png" --markdown
else
  xvfb-run -a "$build/bench/hps_bench_plot" --csv "$csv" --png "$png" --markdown
fi
