#!/usr/bin/env bash
# The paper's Table III for all three classes, and the profile of a frame behind it: runs
# detector_benchmark with the bundled models on the 17 real KITTI frames (camera view; 15 of them
# full scans) and the fifty raw 360-degree scans, the models' own orientation counts, 1 and 2
# threads, and writes between the table3 markers of docs/results.md: the timing table (total,
# per class, features, NMS + refinement, per view and thread count) and per class, layer and
# orientation the thread time, occupied / voted / computed / output cells and the non-zero
# fraction after ReLU (2 threads).  Timing is only meaningful on an idle machine.
# Usage: bash scripts/table3.sh   (needs build/bench/detector_benchmark)
#   SCANS=DIR (default ../shared/data/kitti_raw_unlabelled, relative to the repository root;
#   skipped if missing), MAX_SCANS (default 0: all), REPEATS (default 3), OUT (default
#   build/table3), DOC (default docs/results.md).
set -euo pipefail
cd "$(dirname "$0")/.."
SCANS="${SCANS:-../shared/data/kitti_raw_unlabelled}"
MAX_SCANS="${MAX_SCANS:-0}"
REPEATS="${REPEATS:-3}"
OUT="${OUT:-build/table3}"
DOC="${DOC:-docs/results.md}"
mkdir -p "$OUT"
args=(--orientations 0 --threads 1,2 --repeats "$REPEATS" --json "$OUT/table3.json"
      --table3 "$OUT/table3.md")
if [ -d "$SCANS" ]; then args+=(--scans "$SCANS" --max-scans "$MAX_SCANS"); fi
build/bench/detector_benchmark "${args[@]}" | tee "$OUT/timing.txt"
{
  echo "<!-- table3:begin (scripts/table3.sh writes this block) -->"
  echo "Generated $(date -u +%Y-%m-%dT%H:%MZ) on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)), load average $(cut -d' ' -f1-3 /proc/loadavg) at the end, by \`bash scripts/table3.sh\` (\`build/bench/detector_benchmark ${args[*]}\`):"
  echo
  echo '```'
  cat "$OUT/timing.txt"
  echo '```'
  echo
  cat "$OUT/table3.md"
  echo "<!-- table3:end -->"
} > "$OUT/block.md"
python3 - "$DOC" "$OUT/block.md" <<'PY'
import re, sys
doc, block = sys.argv[1], open(sys.argv[2]).read().rstrip("\n")
text = open(doc).read()
pattern = re.compile(r"<!-- table3:begin.*?<!-- table3:end -->", re.S)
if not pattern.search(text):
    sys.exit(doc + ": no <!-- table3:begin --> ... <!-- table3:end --> block")
open(doc, "w").write(pattern.sub(lambda m: block, text, count=1))
PY
echo "table3.sh: wrote the block in $DOC (figures in $OUT)"
