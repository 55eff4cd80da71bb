#!/usr/bin/env bash
# The training and validation folders the bundled models and the report's studies are trained on,
# made reproducibly (KITTI layout each; frames are deterministic in the seed):
#   sim_train     150 simulated frames, seed 11
#   sim_val        30 simulated frames, seed 12 (never trained on)
#   real_train     the real frames of data/*/ImageSets/train.txt (10 full scans)
#   real_val       the real frames of data/*/ImageSets/val.txt (10, never trained on)
#   hybrid_train   40 hybrid frames, seed 13: simulated objects inserted into real_train's scans
#   sim_vru       300 simulated frames, seed 21, with data/simulation/vru_rich.json's class mix
#                  (pedestrians and cyclists 3-4x as often: the Pedestrian/Cyclist models' positives)
#   hybrid_vru     60 hybrid frames, seed 23, the same class mix, on real_train's scans
#   bank_sim      100 simulated frames, seed 31, with real_train's labelled objects (their real
#                  points) inserted: turned about the sensor to new azimuths at the same range,
#                  mirrored at random (vote3deep_simulate --object-bank, docs/simulation.md)
#   bank_real      40 frames, seed 33: real_train's scans with real_train's objects inserted
#                  the same way and no simulated ones (--bank-only)
# Usage: bash scripts/make_training_data.sh [OUT]   (default build/training-data; needs build/)
# SIM_TRAIN_FRAMES, SIM_VAL_FRAMES, HYBRID_FRAMES, VRU_FRAMES, HYBRID_VRU_FRAMES, BANK_SIM_FRAMES
# and BANK_REAL_FRAMES change the counts. About a minute on 2 cores;
# folders already complete are kept (the simulator resumes and refuses other settings).
# Real frames are KITTI training data, CC BY-NC-SA 3.0 (see data/kitti_sample/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${BIN:-build/apps}"
OUT="${1:-build/training-data}"
THREADS="$(nproc)"
# --overwrite: a folder another simulator revision or other settings wrote is regenerated; one
# this simulator wrote with these settings resumes (finished frames are kept).
SIM=("$BIN"/vote3deep_simulate --overwrite)
mkdir -p "$OUT"

copy_split() {  # copy_split SPLIT DEST: the listed real frames of every bundled set (data/kitti_*)
  local split=$1 dest=$2
  mkdir -p "$dest/velodyne" "$dest/label_2" "$dest/calib" "$dest/image_2"
  for set in $(cd data && ls -d kitti_*); do
    [ -f "data/$set/ImageSets/$split.txt" ] || continue  # a set may hold validation frames only
    while read -r id; do
      [ -n "$id" ] || continue
      cp "data/$set/velodyne/$id.bin" "$dest/velodyne/"
      cp "data/$set/label_2/$id.txt" "$dest/label_2/"
      cp "data/$set/calib/$id.txt" "$dest/calib/"
      [ -f "data/$set/image_2/$id.png" ] && cp "data/$set/image_2/$id.png" "$dest/image_2/"
    done < "data/$set/ImageSets/$split.txt"
  done
}

echo "== real frames (data/*/ImageSets/{train,val}.txt)"
copy_split train "$OUT/real_train"
copy_split val "$OUT/real_val"
echo "== simulated frames"
"${SIM[@]}" -o "$OUT/sim_train" --frames "${SIM_TRAIN_FRAMES:-150}" --seed 11 \
  --threads "$THREADS"
"${SIM[@]}" -o "$OUT/sim_val" --frames "${SIM_VAL_FRAMES:-30}" --seed 12 \
  --threads "$THREADS"
echo "== hybrid frames (simulated objects in the real training scans)"
"${SIM[@]}" -o "$OUT/hybrid_train" --frames "${HYBRID_FRAMES:-40}" --seed 13 \
  --background "$OUT/real_train" --threads "$THREADS"
echo "== pedestrian- and cyclist-rich frames (data/simulation/vru_rich.json)"
"${SIM[@]}" -o "$OUT/sim_vru" --frames "${VRU_FRAMES:-300}" --seed 21 \
  --config data/simulation/vru_rich.json --threads "$THREADS"
"${SIM[@]}" -o "$OUT/hybrid_vru" --frames "${HYBRID_VRU_FRAMES:-60}" --seed 23 \
  --config data/simulation/vru_rich.json --background "$OUT/real_train" --threads "$THREADS"
echo "== real objects of real_train inserted into simulated and real scans (object bank)"
"${SIM[@]}" -o "$OUT/bank_sim" --frames "${BANK_SIM_FRAMES:-100}" --seed 31 \
  --object-bank "$OUT/real_train" --threads "$THREADS"
"${SIM[@]}" -o "$OUT/bank_real" --frames "${BANK_REAL_FRAMES:-40}" --seed 33 \
  --background "$OUT/real_train" --object-bank "$OUT/real_train" --bank-only --threads "$THREADS"
echo "== training data in $OUT"
