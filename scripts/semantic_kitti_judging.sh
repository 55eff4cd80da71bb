#!/usr/bin/env bash
# The second real judging set: the three judging scans of SemanticKITTI (a_000000, b_000720,
# b_001500; never trained or tuned on), whole 360° scans, scored against boxes fitted to their
# instances -- car and pedestrian recall and precision by range with 90 % Wilson intervals
# (vote3deep_semantic_kitti --judge; docs/results.md, "Real scans, round two").  Runs the
# models twice: every detection above -1 (the benchmark's list) and the models' default
# thresholds (what a user gets).
# Usage: bash scripts/semantic_kitti_judging.sh [MODEL_DIR] [OUT]
#   (default MODEL_DIR data/models, OUT build/semantic_kitti_judging)
# SEMANTIC_KITTI: the data folder (default ../shared/data/semantic_kitti beside the checkout's
# parent); SCANS: comma-separated scan ids (default the three judging scans).  Needs build/.
set -euo pipefail
cd "$(dirname "$0")/.."
MODELS="${1:-data/models}"
OUT="${2:-build/semantic_kitti_judging}"
BIN="${BIN:-build/apps}"
SK="${SEMANTIC_KITTI:-../shared/data/semantic_kitti}"
[ -d "$SK" ] || SK=/work/shared/data/semantic_kitti
SCANS="${SCANS:-a_000000,b_000720,b_001500}"
THREADS="${THREADS:-2}"
files=()
IFS=, read -r -a ids <<< "$SCANS"
for id in "${ids[@]}"; do files+=("$SK/velodyne/$id.bin"); done
mkdir -p "$OUT"
"$BIN"/vote3deep_detect "${files[@]}" --models "$MODELS" --format json --threshold -1 \
  --threads "$THREADS" -o "$OUT/det_all" --overwrite > /dev/null
"$BIN"/vote3deep_detect "${files[@]}" --models "$MODELS" --format json \
  --threads "$THREADS" -o "$OUT/det_default" --overwrite > /dev/null
echo "== every detection above -1"
"$BIN"/vote3deep_semantic_kitti "$SK" --scans "$SCANS" --judge "$OUT/det_all" | tee "$OUT/judging_all.md"
echo "== the models' default thresholds"
"$BIN"/vote3deep_semantic_kitti "$SK" --scans "$SCANS" --judge "$OUT/det_default" --objects \
  | tee "$OUT/judging_default.md"
