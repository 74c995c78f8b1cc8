#!/usr/bin/env bash
# The committed report is current: regenerates it with the main command (scripts/reproduce.sh)
# and fails, listing the files, when reports/ then differs from what git has. Run it on a clean
# clone (CI does): runs stored in results/ are reused only when the code that computes them is
# unchanged (docs/formats.md, "Reuse"), so a stale results/ cannot hide a stale report.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/reproduce.sh
changed="$(git status --porcelain --untracked-files=all -- reports/ | grep -v ' reports/COSTS.md$' || true)"
if [ -n "$changed" ]; then
  echo "check-report: reports/ differs from the regenerated report; run scripts/reproduce.sh and commit reports/:" >&2
  echo "$changed" >&2
  git --no-pager diff --stat -- reports/ >&2 || true
  exit 1
fi
echo "check-report: the committed reports/ is what the main command regenerates"
