#!/usr/bin/env bash
# The report's training studies, each trained, evaluated and timed on this machine:
#   sparsity   the paper's Table III: L1 activation penalties (L1S, default 0 1e-3 1e-2 1e-1) per
#              class -> detection time per frame (mean +- std over TIMING_FRAMES camera-view
#              simulated frames, 2 threads), moderate image-plane AP on sim_val and real_val, and
#              the fraction of non-zero cells per layer  => OUT/sparsity.md
#   models     the paper's Fig. 4: Models A-E (MODELS) x hidden filters (FILTERS, default 8 16 32;
#              Model A has no hidden layer and is trained once for all counts)
#              per class -> moderate image-plane AP on sim_val => OUT/models.md, OUT/models_<class>.png
#   sim2real   does the simulator do its job: the class's default model trained on (1) simulated
#              frames only, (2) simulated + hybrid, (3) those + the real training frames -> moderate
#              2D AP on real_val (the benchmark's and at actual recall levels) and on sim_val
#              => OUT/sim2real.md
# Usage: bash scripts/studies.sh sparsity|models|sim2real [OUT]   (default OUT: build/studies)
# Needs build/ and the training data of scripts/make_training_data.sh (DATA, default
# build/training-data; made if missing). Other settings: CLASSES (default "Car Pedestrian Cyclist"),
# EPOCHS (30), THREADS (all cores), TRAIN_FOLDERS, MODELS_L1, TRAIN_ARGS (extra vote3deep_train options; default the bundled
# models' mining settings), SPARSITY_TIMING=0 (train and evaluate now, time in a later rerun on an
# idle machine). Every run is resumable: rerunning the command skips finished runs and
# resumes an interrupted one from its checkpoint.
set -euo pipefail
cd "$(dirname "$0")/.."
STUDY="${1:?usage: studies.sh sparsity|models|sim2real [OUT]}"
OUT="${2:-build/studies}"
BIN="${BIN:-build/apps}"
DATA="${DATA:-build/training-data}"
CLASSES="${CLASSES:-Car Pedestrian Cyclist}"
EPOCHS="${EPOCHS:-30}"
THREADS="${THREADS:-$(nproc)}"
TRAIN_ARGS="${TRAIN_ARGS:---hnm-max-overlap 0.5 --hnm-per-frame 50}"
TIMING_FRAMES="${TIMING_FRAMES:-200}"
L1S="${L1S:-0 1e-3 1e-2 1e-1}"
MODELS="${MODELS:-A B C D E}"
MODELS_L1="${MODELS_L1:-0}"  # the models study's L1 penalty
# The training folders (under DATA, FOLDER[:WEIGHT]), the bundled models' by default; the car
# studies in docs/results.md without the pedestrian/cyclist-rich folders use "sim_train
# hybrid_train real_train:3".
TRAIN_FOLDERS="${TRAIN_FOLDERS:-sim_train sim_vru hybrid_train hybrid_vru real_train:3}"
FILTERS="${FILTERS:-8 16 32}"
mkdir -p "$OUT/runs"
[ -d "$DATA/sim_train" ] || bash scripts/make_training_data.sh "$DATA"

folders() { local out="" f; for f in "$@"; do out="${out:+$out,}$DATA/$f"; done; echo "$out"; }

default_model() { case "$1" in Car) echo B ;; *) echo D ;; esac; }

train() {  # train NAME CLASS MODEL FILTERS L1 [DATA_SPEC]: one resumable run in OUT/runs/NAME
  local name=$1 cls=$2 model=$3 filters=$4 l1=$5 run="$OUT/runs/$1"
  local spec="${6:-$(folders $TRAIN_FOLDERS)}"
  if [ -f "$run/done" ]; then return; fi
  echo "== train $name"
  if [ -f "$run/checkpoint.bin" ]; then
    "$BIN"/vote3deep_train --resume "$run" || return 1
  else
    # No checkpoint: a run that never finished an epoch starts over (--overwrite).
    # shellcheck disable=SC2086
    "$BIN"/vote3deep_train "$spec" \
      --val-data "$DATA/sim_val,$DATA/real_val" --class "$cls" --model "$model" \
      --filters "$filters" --l1 "$l1" --epochs "$EPOCHS" --threads "$THREADS" --seed 1 \
      $TRAIN_ARGS -o "$run" --overwrite || return 1
  fi
  mkdir -p "$run/model" && cp "$run/best.v3dmodel" "$run/model/" || return 1
  touch "$run/done"
}

# The studies reproduce the paper's experiments: boxes at their bin's heading and their score
# cell's centre (--refine-heading none --refine-centre none --refine-box none), as the paper
# reports them.
evaluate() {  # evaluate NAME CLASS SET: moderate AP of run NAME's best model on DATA/SET
  local name=$1 cls=$2 set=$3 run="$OUT/runs/$1"
  [ -f "$run/eval_$set.json" ] && return
  "$BIN"/vote3deep_detect "$DATA/$set/velodyne" --calib "$DATA/$set/calib" --models "$run/model" \
    --classes "$cls" --threads "$THREADS" --refine-heading none --refine-centre none --refine-box none \
    --output "$run/det_$set" --overwrite > /dev/null
  "$BIN"/vote3deep_eval "$run/det_$set" --labels "$DATA/$set/label_2" --metric all \
    --json "$run/eval_$set.json.partial" > /dev/null
  mv "$run/eval_$set.json.partial" "$run/eval_$set.json"
}

case "$STUDY" in
  sparsity)
    "$BIN"/vote3deep_simulate -o "$OUT/timing_frames" --frames "$TIMING_FRAMES" --seed 90210 \
      --threads "$THREADS"
    for cls in $CLASSES; do
      for l1 in $L1S; do
        name="${cls}_$(default_model "$cls")8_l1_$l1"
        train "$name" "$cls" "$(default_model "$cls")" 8 "$l1"
        evaluate "$name" "$cls" sim_val
        evaluate "$name" "$cls" real_val
        run="$OUT/runs/$name"
        [ "${SPARSITY_TIMING:-1}" = 1 ] || continue  # timing later, on an idle machine
        if [ ! -f "$run/timing.json" ]; then
          echo "== time $name on $TIMING_FRAMES frames"
          "$BIN"/vote3deep_detect "$OUT/timing_frames/velodyne" --calib "$OUT/timing_frames/calib" \
            --models "$run/model" --classes "$cls" --threads 2 --refine-heading none \
            --refine-centre none --refine-box none --output "$run/det_timing" --overwrite --stats "$run/timing.json.partial" > /dev/null
          mv "$run/timing.json.partial" "$run/timing.json"
        fi
      done
    done
    if [ "${SPARSITY_TIMING:-1}" != 1 ]; then
      echo "== trained and evaluated; rerun without SPARSITY_TIMING=0 on an idle machine to time"
      exit 0
    fi
    python3 scripts/study_tables.py sparsity "$OUT" "$CLASSES" "$L1S" > "$OUT/sparsity.md"
    cat "$OUT/sparsity.md"
    ;;
  models)
    for cls in $CLASSES; do
      for model in $MODELS; do
        for f in $FILTERS; do
          name="${cls}_${model}${f}"
          # Model A has no hidden layer, so its network does not depend on the filter count: one
          # run serves every count (study_tables.py reads it for each).
          if [ "$model" = A ] && compgen -G "$OUT/runs/${cls}_A*/done" > /dev/null &&
            [ ! -f "$OUT/runs/$name/done" ]; then
            continue
          fi
          # A model that cannot be built for the class's receptive field (Model E's 5^3 + 3^3
          # layers span 7 cells; a pedestrian box is 5 cells wide) is reported as n/a.
          if ! train "$name" "$cls" "$model" "$f" "$MODELS_L1"; then
            echo "== $name failed (see above): n/a in the table"
            continue
          fi
          evaluate "$name" "$cls" sim_val
        done
      done
    done
    python3 scripts/study_tables.py models "$OUT" "$CLASSES" "$MODELS" "$FILTERS"
    for cls in $CLASSES; do "$BIN"/vote3deep_plot "$OUT/models_$cls.json" -o "$OUT/models_$cls.png"; done
    cat "$OUT/models.md"
    ;;
  sim2real)
    for cls in $CLASSES; do
      m="$(default_model "$cls")"
      # (1) the sim_* folders of TRAIN_FOLDERS, (2) + the hybrid_* ones, (3) all of them
      sim=() hyb=()
      for f in $TRAIN_FOLDERS; do
        case "$f" in sim_*) sim+=("$f") ;; hybrid_*) hyb+=("$f") ;; esac
      done
      train "${cls}_${m}8_sim" "$cls" "$m" 8 0 "$(folders "${sim[@]}")"
      train "${cls}_${m}8_sim_hybrid" "$cls" "$m" 8 0 "$(folders "${sim[@]}" "${hyb[@]}")"
      train "${cls}_${m}8_sim_hybrid_real" "$cls" "$m" 8 0
      for v in sim sim_hybrid sim_hybrid_real; do
        for set in sim_val real_val; do evaluate "${cls}_${m}8_$v" "$cls" "$set"; done
      done
    done
    python3 scripts/study_tables.py sim2real "$OUT" "$CLASSES" > "$OUT/sim2real.md"
    cat "$OUT/sim2real.md"
    ;;
  *) echo "studies.sh: unknown study '$STUDY' (sparsity, models or sim2real)" >&2; exit 2 ;;
esac
