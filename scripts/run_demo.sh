#!/usr/bin/env bash
# The main job on the bundled data, for this stage of the project (foundations):
#   1. cell features of every bundled KITTI frame -> PCD (vote3deep_features)
#   2. a small simulated KITTI training set, and hybrid frames (simulated objects inserted into
#      the bundled real scans), with bird's-eye-view PNGs (vote3deep_simulate, vote3deep_bev)
#   3. evaluation of the bundled ground truth against itself and the simulated set's labels
#      against themselves (vote3deep_eval): tables, JSON and PR plots
#   4. a quick run of the engine benchmark (vote3deep_bench --quick)
# Outputs go to ${DEMO_OUT:-build/demo}.  Detection with bundled models comes with the detector.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/apps
BENCH=build/bench
OUT="${DEMO_OUT:-build/demo}"
DATA=data/kitti_sample
mkdir -p "$OUT/features"

echo "== 1. cell features of the bundled frames"
for f in "$DATA"/velodyne/*.bin; do
  id=$(basename "$f" .bin)
  "$BIN"/vote3deep_features "$f" "$OUT/features/$id.pcd"
done

echo "== 2. simulated KITTI frames"
"$BIN"/vote3deep_simulate --out "$OUT/sim" --frames 20 --seed 1 --threads "$(nproc)"
"$BIN"/vote3deep_simulate --out "$OUT/hybrid" --frames 6 --seed 1 --background "$DATA"
"$BIN"/vote3deep_bev --out "$OUT/bev_sim_vs_real.png" "$OUT/sim:000000" "$DATA:000000"
"$BIN"/vote3deep_bev --out "$OUT/bev_hybrid_vs_real.png" "$OUT/hybrid:000000" "$DATA:000000"

echo "== 3. KITTI evaluation (ground truth against itself)"
"$BIN"/vote3deep_eval --gt "$DATA/label_2" --results "$DATA/label_2" --calib "$DATA/calib" \
  --metric all --json "$OUT/eval_sample.json" --plots "$OUT/pr_plots"
"$BIN"/vote3deep_eval --gt "$OUT/sim/label_2" --results "$OUT/sim/label_2" \
  --calib "$OUT/sim/calib" --metric image --json "$OUT/eval_sim.json"

echo "== 4. engine benchmark (quick)"
if [ -x "$BENCH"/vote3deep_bench ]; then
  "$BENCH"/vote3deep_bench --quick --json "$OUT/bench_quick.json"
fi
echo "== demo outputs in $OUT"
