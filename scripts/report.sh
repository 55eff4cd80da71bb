#!/usr/bin/env bash
# The results report's tables, regenerated from the bundled models (data/models) on this machine:
#   intervals_*.txt the 2D AP's 90 % bootstrap interval over frames (BOOTSTRAP resamples)
#   refinement_vs_paper_boxes.txt  the refinements' 2D AP minus the paper's boxes', paired
#                   bootstrap (COMPARE_RESAMPLES, default 500)
#   accuracy.md     image-plane 2D AP (the paper's metric), AOS, BEV AP, 3D AP, 11/40-point, per
#                   class, on (a) a simulated validation set from a seed never used in training and
#                   (b) the real frames no model was trained on (data/*/ImageSets/val.txt),
#                   each also by range from the sensor (0-20, 20-40, 40+ m; eval_*.txt, "range")
#   orientations.md the N trade-off: moderate image AP and time per frame for N orientations, and
#                   the models' own N with the paper's boxes (bin headings, score-cell centres:
#                   no heading or centre refinement)
#   timing.md       whole-detector timing on the 17 real frames (camera view and 360, 1 and 2
#                   threads, per class), and peak memory over a long batch
# Usage: bash scripts/report.sh [OUT]   (default build/report; needs a build in build/)
# Takes ~4-5 min on a 2-core machine with the settings in docs/results.md (defaults: longer);
# SIM_FRAMES, ORIENTATIONS, MEMORY_FRAMES, REPEATS, BOOTSTRAP and ENGINE_PARALLEL=0 (skip the
# engine-parallel timing) adjust it.  SIM_FRAMES >= 100 gives every class >= 41 moderate objects:
# with fewer the benchmark's sampling caps AP below 100 even for a perfect detector (29 cyclists:
# 72.7), and the intervals are wide.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/apps
OUT="${1:-build/report}"
SIM_FRAMES="${SIM_FRAMES:-100}"
BOOTSTRAP="${BOOTSTRAP:-1000}"
# 0 = the models' own orientation counts (each model on the bins it was trained for): the
# headline accuracy and timing; the others run every model at that N (the N trade-off).
ORIENTATIONS="${ORIENTATIONS:-0 2 4 8}"
MEMORY_FRAMES="${MEMORY_FRAMES:-1000}"
REPEATS="${REPEATS:-3}"
SIM_SEED=90210  # never used for training data (vote3deep_train runs use seeds 1-100)
mkdir -p "$OUT"

echo "== simulated validation set (seed $SIM_SEED, $SIM_FRAMES frames)"
"$BIN"/vote3deep_simulate -o "$OUT/sim_val" --frames "$SIM_FRAMES" --seed "$SIM_SEED" \
  --threads "$(nproc)" --overwrite

echo "== real validation frames"
rm -rf "$OUT/real_val" && mkdir -p "$OUT/real_val/label_2" "$OUT/real_val/calib" "$OUT/real_val/velodyne"
for set in $(cd data && ls -d kitti_*); do
  while read -r id; do
    [ -n "$id" ] || continue
    for d in label_2 calib; do cp "data/$set/$d/$id.txt" "$OUT/real_val/$d/"; done
    cp "data/$set/velodyne/$id.bin" "$OUT/real_val/velodyne/"
  done < "data/$set/ImageSets/val.txt"
done

# AP is measured on every detection above score -1, as benchmark submissions report: the models'
# own thresholds (best F1 on sim_val, scripts/calibrate_thresholds.sh) trade recall for a short
# list, which lowers AP a little (docs/results.md).
evaluate() {  # evaluate NAME DATA_DIR ORIENTATIONS [vote3deep_detect options]
  local name=$1 data=$2 n=$3
  shift 3
  "$BIN"/vote3deep_detect "$data/velodyne" --calib "$data/calib" --models data/models \
    --output "$OUT/det_${name}_n$n" --orientations "$n" --overwrite --threshold -1 "$@" \
    --stats "$OUT/det_${name}_n$n.json" > "$OUT/det_${name}_n$n.log" 2>&1
  "$BIN"/vote3deep_eval "$OUT/det_${name}_n$n" --labels "$data/label_2" --metric all \
    --range-bins --json "$OUT/eval_${name}_n$n.json" > "$OUT/eval_${name}_n$n.txt"
}

echo "== accuracy and the N trade-off"
{
  echo "| N | set | Car mod. AP (2D) | Pedestrian mod. AP (2D) | Cyclist mod. AP (2D) | Car mod. AP at recall levels | median ms/frame |"
  echo "|---:|---|---:|---:|---:|---:|---:|"
} > "$OUT/orientations.md"
row() {  # row NAME SET N LABEL: one line of orientations.md
  python3 - "$OUT" "$1" "$3" "$4" "$2" >> "$OUT/orientations.md" <<'PY'
import json, sys
out, name, n, label, set_name = sys.argv[1:]
ev = json.load(open(f"{out}/eval_{name}_n{n}.json"))
st = json.load(open(f"{out}/det_{name}_n{n}.json"))["summary"]
def ap(c, key="AP_11"):
    d = ev["image"].get(c.lower(), {}).get("moderate", {})
    return "%.2f" % d[key] if d.get("n_gt", 0) > 0 and d.get(key) is not None else "-"
print(f"| {label} | {set_name} | {ap('Car')} | {ap('Pedestrian')} | {ap('Cyclist')} "
      f"| {ap('Car', 'AP_11_recall')} | {st['total_ms_median']:.0f} |")
PY
}
for n in $ORIENTATIONS; do
  for set in sim_val real_val; do
    evaluate "$set" "$OUT/$set" "$n"
    row "$set" "$set" "$n" "$([ "$n" = 0 ] && echo own || echo "$n")"
  done
done
# The paper's boxes: every detection at its bin's heading and its score cell's centre (no heading
# or centre refinement, no box fit).
for set in sim_val real_val; do
  evaluate "${set}_paperboxes" "$OUT/$set" 0 --refine-heading none --refine-centre none --refine-box none
  row "${set}_paperboxes" "$set" 0 "own, paper's boxes (no refinement)"
done
cp "$OUT"/eval_sim_val_n0.txt "$OUT"/accuracy_sim_val.txt 2>/dev/null || true
cp "$OUT"/eval_real_val_n0.txt "$OUT"/accuracy_real_val.txt 2>/dev/null || true
# The real validation set has under 40 objects per class: AP at actual recall levels beside the
# benchmark's capped sampling.
"$BIN"/vote3deep_eval "$OUT/det_real_val_n0" --labels "$OUT/real_val/label_2" --metric all \
  --recall-sampled > "$OUT/accuracy_real_val_recall.txt"
# How far each 2D AP could move with other frames of the same kind: bootstrap over frames.
"$BIN"/vote3deep_eval "$OUT/det_sim_val_n0" --labels "$OUT/sim_val/label_2" --metric image \
  --bootstrap "$BOOTSTRAP" --json "$OUT/intervals_sim_val.json" > "$OUT/intervals_sim_val.txt"
"$BIN"/vote3deep_eval "$OUT/det_real_val_n0" --labels "$OUT/real_val/label_2" --metric image \
  --recall-sampled --bootstrap "$BOOTSTRAP" --json "$OUT/intervals_real_val.json" \
  > "$OUT/intervals_real_val.txt"
# Whether the refinements beat the paper's boxes beyond the frames' noise: paired bootstrap.
"$BIN"/vote3deep_eval "$OUT/det_sim_val_n0" --labels "$OUT/sim_val/label_2" --metric image \
  --compare "$OUT/det_sim_val_paperboxes_n0" --bootstrap "${COMPARE_RESAMPLES:-500}" \
  --compare-json "$OUT/refinement_vs_paper_boxes.json" > "$OUT/refinement_vs_paper_boxes.txt"

echo "== timing on the real frames"
build/bench/detector_benchmark --orientations 0 --threads 1,2 --repeats "$REPEATS" \
  --memory-frames "$MEMORY_FRAMES" --json "$OUT/timing.json" | tee "$OUT/timing.txt"
if [ "${ENGINE_PARALLEL:-1}" = 1 ]; then
  build/bench/detector_benchmark --orientations 0 --threads 2 --repeats "$REPEATS" \
    --engine-parallel | tee "$OUT/timing_engine_parallel.txt"
fi
echo "== report in $OUT"
