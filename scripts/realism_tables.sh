#!/usr/bin/env bash
# The simulator's realism tables (docs/simulation.md), from the tests that check them: the
# RealismComparison and SimToRealComparison tests assert the limits and record each table as a
# test property; this script runs them and writes the tables as Markdown:
#   OUT/realism_table.md          simulated frames vs the real sample frames
#   OUT/realism_table_hybrid.md   hybrid frames vs the real sample frames
#   OUT/sim_to_real_table.md      the detector's-eye comparison (SimToRealStatistics)
# Usage: bash scripts/realism_tables.sh [OUT]   (default OUT: build/studies/realism)
# Needs build/ (the test_simulation executable).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-build/studies/realism}"
TEST="${TEST:-build/test/simulation/test_simulation}"
mkdir -p "$OUT"
"$TEST" --gtest_filter='RealismComparison.*:SimToRealComparison.DefaultSimulatorStaysCloseToTheRealFrames' \
  --gtest_output="xml:$OUT/realism_tests.xml"
python3 - "$OUT" <<'PY'
import sys
import xml.etree.ElementTree as ET
out = sys.argv[1]
tables = {"realism_table", "realism_table_hybrid", "sim_to_real_table"}
found = set()
for case in ET.parse(out + "/realism_tests.xml").iter("testcase"):
    for prop in case.iter("property"):
        name = prop.get("name")
        if name in tables:
            with open(f"{out}/{name}.md", "w") as f:
                f.write(prop.get("value"))
            found.add(name)
missing = tables - found
if missing:
    sys.exit("realism_tables.sh: the tests recorded no " + ", ".join(sorted(missing)))
for name in sorted(found):
    print(f"{out}/{name}.md")
PY
