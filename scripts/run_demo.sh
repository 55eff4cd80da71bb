#!/usr/bin/env bash
# The main job on the bundled data with the bundled models:
#   1. detection (vote3deep_detect, data/models: Car, Pedestrian, Cyclist) on the 20 bundled real
#      KITTI frames, cropped to the camera's view: one KITTI result file per frame, the
#      detections per frame and the timing table
#   2. the evaluator's table (vote3deep_eval) on the real frames that no model was trained on
#      (data/*/ImageSets/val.txt), image-plane AP as in the paper plus BEV and 3D
#   3. pictures of one validation frame (vote3deep_demo): bird's-eye view and camera image with
#      detections and ground truth
#   4. a small simulated KITTI set and hybrid frames with a bird's-eye view (vote3deep_simulate,
#      vote3deep_bev), and the cell features of one frame (vote3deep_features)
# Outputs go to ${DEMO_OUT:-build/demo}.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/apps
OUT="${DEMO_OUT:-build/demo}"
THREADS="$(nproc)"
rm -rf "$OUT"
mkdir -p "$OUT/detections" "$OUT/real_val/label_2" "$OUT/features"

echo "== 1. detection with the bundled models on the bundled real frames (camera view)"
for set in $(cd data && ls -d kitti_*); do
  "$BIN"/vote3deep_detect "data/$set/velodyne" --calib "data/$set/calib" --models data/models \
    --output "$OUT/detections" --threads "$THREADS" --stats "$OUT/detect_stats_$set.json"
done
for f in "$OUT"/detections/*.txt; do
  printf '%s: %s detections\n' "$(basename "$f" .txt)" "$(wc -l < "$f")"
done

echo "== 2. KITTI evaluation on the real frames no model was trained on"
: > "$OUT/real_val/ids.txt"
for set in $(cd data && ls -d kitti_*); do
  while read -r id; do
    [ -n "$id" ] || continue
    cp "data/$set/label_2/$id.txt" "$OUT/real_val/label_2/"
    echo "$id" >> "$OUT/real_val/ids.txt"
  done < "data/$set/ImageSets/val.txt"
done
"$BIN"/vote3deep_eval "$OUT/detections" --labels "$OUT/real_val/label_2" \
  --split "$OUT/real_val/ids.txt" --metric all --range-bins --json "$OUT/eval_real_val.json"
echo "-- the same, AP at actual recall levels (the 10 frames hold under 40 objects per class, which"
echo "   caps the benchmark's sampling above)"
"$BIN"/vote3deep_eval "$OUT/detections" --labels "$OUT/real_val/label_2" \
  --split "$OUT/real_val/ids.txt" --metric image --recall-sampled

echo "== 3. pictures of a validation frame"
"$BIN"/vote3deep_demo data/kitti_extra/velodyne/000016.bin --models data/models \
  -o "$OUT/demo_000016" --threads "$THREADS"

echo "== 4. simulated and hybrid frames, cell features"
"$BIN"/vote3deep_simulate -o "$OUT/sim" --frames 10 --seed 1 --threads "$THREADS"
"$BIN"/vote3deep_simulate -o "$OUT/hybrid" --frames 4 --seed 1 --background data/kitti_sample
"$BIN"/vote3deep_bev -o "$OUT/bev_sim_hybrid_real.png" "$OUT/sim:000000" \
  "$OUT/hybrid:000000" data/kitti_sample:000000
"$BIN"/vote3deep_features data/kitti_sample/velodyne/000000.bin -o "$OUT/features/000000.pcd"
echo "== demo outputs in $OUT"
