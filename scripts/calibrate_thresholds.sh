#!/usr/bin/env bash
# Sets each model's detection score threshold -- what vote3deep_detect writes by default -- to the
# score of its best F1 (moderate, image-plane 2D) on a validation set minus MARGIN (default 2),
# not below FLOOR (default -1, where the report's AP runs cut):
# the default output then scores the AP of every detection (the benchmark takes every detection)
# at a fifth of the lines (docs/detection.md, "The default score threshold"); MARGIN=0 gives the
# best-F1 threshold itself, a user's short list (the trainer writes threshold 0).
# Usage: bash scripts/calibrate_thresholds.sh VAL_DIR [MODEL_DIR]   (default MODEL_DIR data/models)
# VAL_DIR is a KITTI-layout folder (velodyne/, label_2/, calib/), e.g. the simulated validation set
# of scripts/make_training_data.sh. Needs build/.
set -euo pipefail
cd "$(dirname "$0")/.."
VAL="${1:?usage: calibrate_thresholds.sh VAL_DIR [MODEL_DIR]}"
MODELS="${2:-data/models}"
BIN="${BIN:-build/apps}"
MARGIN="${MARGIN:-2}"
FLOOR="${FLOOR:--1}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
for model in "$MODELS"/*.v3dmodel; do
  cls="$("$BIN"/vote3deep_model "$model" | sed -n 's/^  class \([A-Za-z_]*\),.*/\1/p')"
  mkdir -p "$WORK/$cls/model" && cp "$model" "$WORK/$cls/model/"
  "$BIN"/vote3deep_detect "$VAL/velodyne" --calib "$VAL/calib" --models "$WORK/$cls/model" \
    --classes "$cls" --threshold -1 --output "$WORK/$cls/det" > /dev/null
  "$BIN"/vote3deep_eval "$WORK/$cls/det" --labels "$VAL/label_2" --metric image \
    --plots "$WORK/$cls/plots" > /dev/null
  lower="$(echo "$cls" | tr '[:upper:]' '[:lower:]')"
  read -r t f1 t_f1 < <(python3 - "$WORK/$cls/plots/image_$lower.csv" "$MARGIN" "$FLOOR" <<'PY'
import csv, sys
best = None
for row in csv.DictReader(open(sys.argv[1])):
    if row["difficulty"] != "moderate":
        continue
    r, p = float(row["recall"]), float(row["precision"])
    f1 = 2 * p * r / (p + r) if p + r > 0 else 0.0
    if best is None or f1 > best[1]:
        best = (float(row["score_threshold"]), f1)
print("%.4f %.3f %.4f" % (max(best[0] - float(sys.argv[2]), float(sys.argv[3])), best[1], best[0])
      if best else "nan 0 nan")
PY
)
  if [ "$t" = nan ]; then echo "$model: no true positives on $VAL, threshold kept"; continue; fi
  "$BIN"/vote3deep_model "$model" --set-threshold "$t" -o "$model" \
    --note "best moderate 2D F1 ($f1 at $t_f1) on $(basename "$VAL") minus $MARGIN, not below $FLOOR (scripts/calibrate_thresholds.sh)"
done
