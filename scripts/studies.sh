#!/usr/bin/env bash
# The report's training studies, each trained, evaluated and timed on this machine:
#   sparsity   the paper's Table III: L1 activation penalties (L1S, default 0 1e-3 1e-2 1e-1) per
#              class -> detection time per frame (mean +- std over TIMING_FRAMES camera-view
#              simulated frames, 2 threads), moderate image-plane AP on sim_val and real_val, and
#              the fraction of non-zero cells per layer  => OUT/sparsity.md
#   models     the paper's Fig. 4: Models A-E (MODELS) x hidden filters (FILTERS, default 8 16 32)
#              per class -> moderate image-plane AP on sim_val => OUT/models.md, OUT/models_<class>.png
#   sim2real   does the simulator do its job: the class's default model trained on (1) simulated
#              frames only, (2) simulated + hybrid, (3) those + the real training frames -> moderate
#              2D AP on real_val (the benchmark's and at actual recall levels) and on sim_val
#              => OUT/sim2real.md
# Usage: bash scripts/studies.sh sparsity|models|sim2real [OUT]   (default OUT: build/studies)
# Needs build/ and the training data of scripts/make_training_data.sh (DATA, default
# build/training-data; made if missing). Other settings: CLASSES (default "Car Pedestrian Cyclist"),
# EPOCHS (30), THREADS (all cores), TRAIN_ARGS (extra vote3deep_train options; default the bundled
# models' mining settings). Every run is resumable: rerunning the command skips finished runs and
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
FILTERS="${FILTERS:-8 16 32}"
mkdir -p "$OUT/runs"
[ -d "$DATA/sim_train" ] || bash scripts/make_training_data.sh "$DATA"

default_model() { case "$1" in Car) echo B ;; *) echo D ;; esac; }

train() {  # train NAME CLASS MODEL FILTERS L1 [DATA_SPEC]: one resumable run in OUT/runs/NAME
  local name=$1 cls=$2 model=$3 filters=$4 l1=$5 run="$OUT/runs/$1"
  local spec="${6:-$DATA/sim_train,$DATA/hybrid_train,$DATA/real_train:3}"
  if [ -f "$run/done" ]; then return; fi
  echo "== train $name"
  if [ -f "$run/checkpoint.bin" ]; then
    "$BIN"/vote3deep_train --resume "$run"
  else
    # shellcheck disable=SC2086
    "$BIN"/vote3deep_train --data "$spec" \
      --val-data "$DATA/sim_val,$DATA/real_val" --class "$cls" --model "$model" \
      --filters "$filters" --l1 "$l1" --epochs "$EPOCHS" --threads "$THREADS" --seed 1 \
      $TRAIN_ARGS --out "$run"
  fi
  mkdir -p "$run/model" && cp "$run/best.v3dmodel" "$run/model/"
  touch "$run/done"
}

evaluate() {  # evaluate NAME CLASS SET: moderate AP of run NAME's best model on DATA/SET
  local name=$1 cls=$2 set=$3 run="$OUT/runs/$1"
  [ -f "$run/eval_$set.json" ] && return
  "$BIN"/vote3deep_detect "$DATA/$set/velodyne" --calib "$DATA/$set/calib" --models "$run/model" \
    --classes "$cls" --threads "$THREADS" --output "$run/det_$set" --overwrite > /dev/null
  "$BIN"/vote3deep_eval --gt "$DATA/$set/label_2" --results "$run/det_$set" --metric all \
    --json "$run/eval_$set.json.partial" > /dev/null
  mv "$run/eval_$set.json.partial" "$run/eval_$set.json"
}

case "$STUDY" in
  sparsity)
    "$BIN"/vote3deep_simulate --out "$OUT/timing_frames" --frames "$TIMING_FRAMES" --seed 90210 \
      --threads "$THREADS"
    for cls in $CLASSES; do
      for l1 in $L1S; do
        name="${cls}_$(default_model "$cls")8_l1_$l1"
        train "$name" "$cls" "$(default_model "$cls")" 8 "$l1"
        evaluate "$name" "$cls" sim_val
        evaluate "$name" "$cls" real_val
        run="$OUT/runs/$name"
        if [ ! -f "$run/timing.json" ]; then
          echo "== time $name on $TIMING_FRAMES frames"
          "$BIN"/vote3deep_detect "$OUT/timing_frames/velodyne" --calib "$OUT/timing_frames/calib" \
            --models "$run/model" --classes "$cls" --threads 2 --output "$run/det_timing" \
            --overwrite --stats "$run/timing.json.partial" > /dev/null
          mv "$run/timing.json.partial" "$run/timing.json"
        fi
      done
    done
    python3 - "$OUT" "$CLASSES" "$L1S" > "$OUT/sparsity.md" <<'PY'
import json, statistics, sys
out, classes, l1s = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
def ap(run, s, cls):
    try:
        d = json.load(open(f"{run}/eval_{s}.json"))["image"][cls.lower()]["moderate"]
        return "%.1f" % d["AP_11"] if d["n_gt"] > 0 else "n/a"
    except (KeyError, FileNotFoundError):
        return "n/a"
print("| class | L1 | ms per frame (mean ± std) | frames | moderate AP sim_val | moderate AP real_val "
      "| non-zero cells per layer (%) | output cells per layer |")
print("|---|---:|---:|---:|---:|---:|---|---|")
for cls in classes:
    model = "B" if cls == "Car" else "D"
    for l1 in l1s:
        run = f"{out}/runs/{cls}_{model}8_l1_{l1}"
        t = json.load(open(f"{run}/timing.json"))
        frames = t["frames"]
        ms = [f["class_ms"][cls] for f in frames]
        nl = len(frames[0]["layers"][cls])
        nz = [statistics.mean(f["layers"][cls][k]["fraction_nonzero"] for f in frames) for k in range(nl)]
        co = [statistics.mean(f["layers"][cls][k]["cells_out"] for f in frames) for k in range(nl)]
        print(f"| {cls} | {l1} | {statistics.mean(ms):.0f} ± {statistics.pstdev(ms):.0f} | {len(ms)} "
              f"| {ap(run, 'sim_val', cls)} | {ap(run, 'real_val', cls)} "
              f"| {' / '.join('%.1f' % (100 * v) for v in nz)} | {' / '.join('%.0f' % v for v in co)} |")
PY
    cat "$OUT/sparsity.md"
    ;;
  models)
    for cls in $CLASSES; do
      for model in $MODELS; do
        for f in $FILTERS; do
          name="${cls}_${model}${f}"
          train "$name" "$cls" "$model" "$f" 0
          evaluate "$name" "$cls" sim_val
        done
      done
    done
    python3 - "$OUT" "$CLASSES" "$MODELS" "$FILTERS" <<'PY'
import json, sys
out, classes, models, filters = sys.argv[1], *[a.split() for a in sys.argv[2:]]
md = ["| class | model | " + " | ".join(f"{f} filters" for f in filters) + " |",
      "|---|---|" + "---:|" * len(filters)]
for cls in classes:
    series = []
    for m in models:
        ys = []
        for f in filters:
            try:
                ys.append(json.load(open(f"{out}/runs/{cls}_{m}{f}/eval_sim_val.json"))
                          ["image"][cls.lower()]["moderate"]["AP_11"])
            except (KeyError, FileNotFoundError):
                ys.append(None)
        series.append({"label": f"Model {m}", "x": [int(f) for f in filters], "y": ys})
        md.append(f"| {cls} | {m} | " + " | ".join("-" if y is None else "%.1f" % y for y in ys) + " |")
    json.dump({"title": f"{cls}: moderate image-plane AP on sim_val (Fig. 4)",
               "x_label": "filters per hidden layer", "y_label": "AP %", "series": series},
              open(f"{out}/models_{cls}.json", "w"))
open(f"{out}/models.md", "w").write("\n".join(md) + "\n")
PY
    for cls in $CLASSES; do "$BIN"/vote3deep_plot --spec "$OUT/models_$cls.json" --out "$OUT/models_$cls.png"; done
    cat "$OUT/models.md"
    ;;
  sim2real)
    for cls in $CLASSES; do
      m="$(default_model "$cls")"
      train "${cls}_${m}8_sim" "$cls" "$m" 8 0 "$DATA/sim_train"
      train "${cls}_${m}8_sim_hybrid" "$cls" "$m" 8 0 "$DATA/sim_train,$DATA/hybrid_train"
      train "${cls}_${m}8_sim_hybrid_real" "$cls" "$m" 8 0
      for v in sim sim_hybrid sim_hybrid_real; do
        for set in sim_val real_val; do evaluate "${cls}_${m}8_$v" "$cls" "$set"; done
      done
    done
    python3 - "$OUT" "$CLASSES" > "$OUT/sim2real.md" <<'PY'
import json, sys
out, classes = sys.argv[1], sys.argv[2].split()
names = {"sim": "(1) simulated only", "sim_hybrid": "(2) simulated + hybrid",
         "sim_hybrid_real": "(3) simulated + hybrid + real (weight 3)"}
def get(run, s, cls, metric, key):
    try:
        d = json.load(open(f"{run}/eval_{s}.json"))[metric][cls.lower()]["moderate"]
        return "%.1f" % d[key] if d["n_gt"] > 0 and d[key] is not None else "n/a"
    except (KeyError, FileNotFoundError):
        return "n/a"
print("| class | training data | sim_val 2D | real_val 2D (benchmark) | real_val 2D (at recall levels) "
      "| real_val BEV (at recall levels) |")
print("|---|---|---:|---:|---:|---:|")
for cls in classes:
    m = "B" if cls == "Car" else "D"
    for v, label in names.items():
        run = f"{out}/runs/{cls}_{m}8_{v}"
        print(f"| {cls} | {label} | {get(run, 'sim_val', cls, 'image', 'AP_11')} "
              f"| {get(run, 'real_val', cls, 'image', 'AP_11')} "
              f"| {get(run, 'real_val', cls, 'image', 'AP_11_recall')} "
              f"| {get(run, 'real_val', cls, 'bev', 'AP_11_recall')} |")
PY
    cat "$OUT/sim2real.md"
    ;;
  *) echo "studies.sh: unknown study '$STUDY' (sparsity, models or sim2real)" >&2; exit 2 ;;
esac
