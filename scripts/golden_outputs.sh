#!/usr/bin/env bash
# The golden vote3deep_detect outputs (test/detection/golden): the bundled models (data/models)
# on the bundled frames, with each frame's calibration (calib/), without one (uncalibrated/),
# with the options that change detection overridden (options/), and the sensor-frame JSON of
# the calibrated run (json/: the detections in the camera's view).  DetectApp.GoldenOutputs runs
# this script into a scratch folder and compares every file byte for byte with the checked-in
# ones, so the commands live here only.  After a deliberate change of the detections (new
# models, a detector change) regenerate the files with
#   bash scripts/golden_outputs.sh
# and say in the commit why they changed.
# Usage: bash scripts/golden_outputs.sh [OUT]   (default OUT: test/detection/golden)
# DETECT: the vote3deep_detect executable (default build/apps/vote3deep_detect); DATA: the data
# folder (default data).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-test/detection/golden}"
DETECT="${DETECT:-build/apps/vote3deep_detect}"
DATA="${DATA:-data}"
detect() { "$DETECT" "$@" -m "$DATA/models" -t 2 --overwrite; }
for s in kitti_sample kitti_extra; do
  detect "$DATA/$s/velodyne" -c "$DATA/$s/calib" -o "$OUT/calib"
  detect "$DATA/$s/velodyne" -c "$DATA/$s/calib" -o "$OUT/json" --format json
done
detect "$DATA/kitti_sample/velodyne" "$DATA/kitti_extra/velodyne" -o "$OUT/uncalibrated"
detect "$DATA/kitti_sample/velodyne" -c "$DATA/kitti_sample/calib" -o "$OUT/options" \
  --orientations 4 --nms 3d --nms-overlap 0.2 --refine-heading none --refine-centre Pedestrian \
  --threshold 0.5 --classes Car,Pedestrian
