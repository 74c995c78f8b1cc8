#!/usr/bin/env bash
# Whole-pipeline timing (docs/performance.md, "Whole pipeline"): runs a command
# under GNU time and prints its wall time and peak resident set size. A measurement, not a
# test: it never fails because something is slow.
#
#   bash benchmarks/pipeline.sh                       # times the README's main command
#   bash benchmarks/pipeline.sh bash scripts/test.sh  # times any other command
#
# The command runs from the repository root (the README's commands are written relative to
# it), with its own output passed through; the exit status is the command's. Peak RSS is GNU
# time's "Maximum resident set size": the largest single process of the command's tree
# (getrusage), not the sum over processes that ran side by side.
set -euo pipefail

if [[ "${1:-}" == "-h" || "${1:-}" == "--help" ]]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi

root="$(cd "$(dirname "$0")/.." && pwd)"
if [[ $# -eq 0 ]]; then
  set -- bash scripts/reproduce.sh
fi
if [[ ! -x /usr/bin/time ]]; then
  echo "pipeline.sh: /usr/bin/time (GNU time) not found; install it with: apt-get install time" >&2
  exit 2
fi

report="$(mktemp "${TMPDIR:-/tmp}/abcirl-pipeline.XXXXXX")"
trap 'rm -f "$report"' EXIT

status=0
(cd "$root" && /usr/bin/time -v -o "$report" "$@") || status=$?

# GNU time prints "Elapsed (wall clock) time (h:mm:ss or m:ss): 1:02.35".
elapsed="$(sed -n 's/^[[:space:]]*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$report")"
peak_kib="$(sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$report")"
wall_seconds="$(awk -v t="$elapsed" 'BEGIN {
  n = split(t, part, ":"); s = 0
  for (i = 1; i <= n; ++i) s = s * 60 + part[i]
  printf "%.2f", s
}')"

printf -v shown '%q ' "$@"
echo "pipeline: command: ${shown% }"
echo "pipeline: exit status: $status"
echo "pipeline: wall time: ${wall_seconds} s (${elapsed})"
if [[ -n "$peak_kib" ]]; then
  echo "pipeline: peak RSS: $(awk -v k="$peak_kib" 'BEGIN { printf "%.1f", k / 1024 }') MiB (${peak_kib} KiB)"
else
  echo "pipeline: peak RSS: not reported by /usr/bin/time"
fi
exit "$status"
