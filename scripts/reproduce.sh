#!/usr/bin/env bash
# The main job: set up, build, run the three experiments of the study with every method, and
# regenerate reports/REPORT.md and reports/figures/ from the result tables. Runs whose
# configuration and code are unchanged are reused from results/ (docs/formats.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh -DABCIRL_BUILD_TESTS=OFF
threads="${THREADS:-$(nproc)}"
# results/<name>/ belongs to this script: a config whose list of runs changed replaces its old
# results (--replace) instead of stopping (docs/formats.md, "What the runner refuses").
./build/experiments/abcirl run experiments/configs/experiment1.json \
  experiments/configs/experiment2.json experiments/configs/experiment3.json \
  --out results --threads "$threads" --replace
# A takeover rule unlike the study's (report section "Who is in control"): 10 runs, one method.
./build/experiments/abcirl run experiments/configs/experiment4.json \
  --out results --threads "$threads" --replace
# The kernel-bandwidth study (report section 9): the grid scheme at 15 kernel widths.
# Their report sections read the tables only, so no per-step files (results stay small).
./build/experiments/abcirl run experiments/configs/sweep1.json \
  experiments/configs/sweep2.json experiments/configs/sweep3.json \
  --out results --threads "$threads" --replace --per-step none
# Off-grid truths (report section 8): the calibration experiment, and the grid methods on a
# finer grid for the study's runs.
./build/experiments/abcirl run experiments/configs/calibration.json \
  experiments/configs/fine-grid-experiment1.json experiments/configs/fine-grid-experiment2.json \
  --out results --threads "$threads" --replace --per-step none
./build/reports/abcirl-report --results results --out reports
echo "reproduce: reports/REPORT.md regenerated"
