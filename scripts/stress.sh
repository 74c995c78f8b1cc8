#!/usr/bin/env bash
# Stress test of the results folders' safety (docs/formats.md, "What the runner refuses" and
# "The report folder"), as a hostile but realistic user would try it, on the real programs:
#   ownership    a user's files beside or inside abcirl's (an experiment.json of their own,
#                held_out.csv, runs/<run>/NOTES.txt, a backup copy of a run folder, report
#                files without or with a faked manifest) are never overwritten or removed;
#   interruption SIGINT, SIGTERM and SIGKILL at random moments of a run: exit 130 (or the run
#                finished), no temporary left, a rerun completes the same bytes as a clean run;
#   mixing       a rerun with another configuration stopped part-way (a signal, a full disk)
#                and reports generated while a run writes: no report ever reads two batches.
# Bounded in time (about a minute on 2 cores; STRESS_TRIALS sets the number of random
# interruptions). Needs the build (scripts/build.sh); BUILD_DIR overrides build/.
set -euo pipefail
cd "$(dirname "$0")/.."
build="$(realpath -m "${BUILD_DIR:-build}")"
abcirl="$build/experiments/abcirl"
report="$build/reports/abcirl-report"
for program in "$abcirl" "$report"; do
  [ -x "$program" ] || { echo "stress: $program missing: run scripts/build.sh" >&2; exit 2; }
done
trials="${STRESS_TRIALS:-6}"
work="$(mktemp -d "${TMPDIR:-/tmp}/abcirl-stress-XXXXXX")"
trap 'rm -rf "$work"' EXIT
start=$SECONDS
failures=0
fail() {
  echo "stress: FAIL: $*" >&2
  failures=$((failures + 1))
}
# Runs a command with a time limit; its exit code in $code, its output in $work/last.log.
run() {
  code=0
  timeout 120 "$@" >"$work/last.log" 2>&1 || code=$?
}
same_file() { cmp -s "$1" "$2"; }
partials() { find "$1" -name '*.partial-*' 2>/dev/null; }
# Every run folder's batch fingerprint is the experiment.json's: the folder holds one batch.
one_batch() {
  local folder=$1 batch
  batch=$(grep -o '"batch_fingerprint": "[0-9a-f]*"' "$folder/experiment.json")
  [ -z "$(grep -L -F "$batch" "$folder"/runs/*/run.json)" ]
}

# Eight runs of a fraction of a second each: long enough to interrupt, short enough to repeat.
config() {  # name, max_transitions, extra keys
  cat >"$work/$1.json" <<EOF
{"name": "$1", "ais": [{"sigma": 0.55, "alpha": 0.72}, {"sigma": 0.62, "alpha": 0.98}],
 "obstacle_sets": [1, 2, 3, 4], "max_transitions": $2, "pooled_mle": false,
 "methods": ["grid/exponential"]$3}
EOF
  echo "$work/$1.json"
}

# ---- ownership ---------------------------------------------------------------------------------
tiny=$(config tiny 60 "")
run "$abcirl" run "$tiny" --out "$work/own" -q
[ "$code" -eq 0 ] || fail "a clean run exited $code: $(cat "$work/last.log")"
mkdir -p "$work/in"
# The run's trajectory as it is stored (compressed): infer reads p1.transitions.csv.zst when given
# p1.transitions.csv.
cp "$work/own/tiny/runs/ai1-set01/trajectory.transitions.csv.zst" "$work/in/p1.transitions.csv.zst"
cp "$work/own/tiny/runs/ai1-set01/trajectory.obstacles.csv.zst" "$work/in/p1.obstacles.csv.zst"
for case in experiment-json held-out; do
  folder="$work/user-$case"
  mkdir -p "$folder"
  if [ "$case" = experiment-json ]; then
    echo '{"name":"user"}' >"$folder/experiment.json"
    echo 'my,own' >"$folder/r2.csv"
  else
    echo 'USER DATA' >"$folder/held_out.csv"
  fi
  cp -r "$folder" "$folder.before"
  run "$abcirl" infer "$work/in/p1.transitions.csv" --out "$folder" -m grid/gaussian --no-mle -q
  [ "$code" -eq 2 ] || fail "infer into a folder with a user's $case exited $code"
  diff -r "$folder" "$folder.before" >/dev/null || fail "infer changed a user's $case folder"
  run "$abcirl" merge "$work/own/tiny" --out "$folder"
  [ "$code" -eq 2 ] || fail "merge into a folder with a user's $case exited $code"
  diff -r "$folder" "$folder.before" >/dev/null || fail "merge changed a user's $case folder"
done
echo 'my notes' >"$work/own/tiny/runs/ai1-set01/NOTES.txt"
run "$abcirl" run "$(config tiny 60 ', "snapshot_steps": [3]')" --out "$work/own" -q --replace
[ "$code" -eq 2 ] || fail "a rerun over a run folder with NOTES.txt exited $code"
[ -f "$work/own/tiny/runs/ai1-set01/NOTES.txt" ] || fail "NOTES.txt was removed"
rm -f "$work/own/tiny/runs/ai1-set01/NOTES.txt"
cp -r "$work/own/tiny/runs/ai1-set01" "$work/own/tiny/runs/backup-ai1"
run "$abcirl" infer "$work/in/p1.transitions.csv" --out "$work/own/tiny" -m grid/gaussian \
  --no-mle -q --replace
[ "$code" -eq 0 ] || fail "infer --replace exited $code: $(cat "$work/last.log")"
[ -f "$work/own/tiny/runs/backup-ai1/run.json" ] || fail "--replace removed runs/backup-ai1"
[ ! -e "$work/own/tiny/runs/ai1-set02" ] || fail "--replace left the replaced batch's runs"

# The report: a faked manifest entry and a folder without a manifest lose nothing.
run "$abcirl" run "$tiny" --out "$work/reportable" -q
run "$report" --results "$work/reportable" --out "$work/report" -q
[ "$code" -eq 0 ] || fail "a report of clean results exited $code: $(cat "$work/last.log")"
echo 'my notes' >"$work/report/notes.md"
echo "0123456789abcdef notes.md" >>"$work/report/.abcirl-report-manifest"
run "$report" --results "$work/reportable" --out "$work/report" -q
[ "$code" -eq 2 ] || fail "a report with an edited manifest exited $code"
[ -f "$work/report/notes.md" ] || fail "the report removed notes.md listed in its manifest"
mkdir -p "$work/bare/figures"
echo '<svg>mine</svg>' >"$work/bare/figures/fig02-posteriors.svg"
run "$report" --results "$work/reportable" --out "$work/bare" -q
[ "$code" -eq 2 ] || fail "a report into a folder without a manifest exited $code"
grep -q mine "$work/bare/figures/fig02-posteriors.svg" || fail "the report overwrote a user's figure"
echo "stress: ownership checked ($((SECONDS - start)) s)"

# ---- interruption ------------------------------------------------------------------------------
long=$(config stress 1500 "")
run "$abcirl" run "$long" --out "$work/clean" -q
[ "$code" -eq 0 ] || fail "the clean run exited $code"
compare_clean() {  # folder: the same bytes as the clean run, timings.csv.zst apart
  diff -r -x 'timings.csv*' "$1/stress" "$work/clean/stress" >/dev/null ||
    fail "$2: the completed results differ from a clean run's"
}
signals=(INT TERM KILL INT TERM INT)
for trial in $(seq 1 "$trials"); do
  out="$work/interrupted-$trial"
  signal=${signals[$(((trial - 1) % ${#signals[@]}))]}
  delay=$(awk -v seed="$trial$RANDOM" 'BEGIN { srand(seed); printf "%.2f", 0.2 + 2.5 * rand() }')
  "$abcirl" run "$long" --out "$out" -q >"$work/trial.log" 2>&1 &
  pid=$!
  sleep "$delay"
  kill -s "$signal" "$pid" 2>/dev/null || true
  code=0
  { wait "$pid"; } 2>/dev/null || code=$?
  case "$signal:$code" in
    INT:130 | TERM:130 | KILL:137 | *:0) ;;
    *) fail "SIG$signal after $delay s: exit $code: $(cat "$work/trial.log")" ;;
  esac
  if [ "$signal" != KILL ] && [ -n "$(partials "$out")" ]; then
    fail "SIG$signal after $delay s left temporaries: $(partials "$out")"
  fi
  run "$abcirl" run "$long" --out "$out" -q
  [ "$code" -eq 0 ] || fail "the rerun after SIG$signal exited $code: $(cat "$work/last.log")"
  [ -z "$(partials "$out")" ] || fail "the rerun after SIG$signal left $(partials "$out")"
  compare_clean "$out" "SIG$signal after $delay s"
done
# The report: Ctrl-C while gnuplot draws exits 130 and leaves no work folder, in the output
# folder or in the system's temporary folder.
printf '#!/bin/bash\n[ "$1" = --version ] && exec gnuplot --version\nexec sleep 20\n' >"$work/slow"
chmod +x "$work/slow"
mkdir -p "$work/tmp"
TMPDIR="$work/tmp" "$report" --results "$work/reportable" --out "$work/stopped-report" \
  --gnuplot "$work/slow" -q >"$work/trial.log" 2>&1 &
pid=$!
sleep 1.5
kill -s INT "$pid" 2>/dev/null || true
code=0
{ wait "$pid"; } 2>/dev/null || code=$?
[ "$code" -eq 130 ] || fail "SIGINT on the report: exit $code: $(cat "$work/trial.log")"
[ -z "$(ls -A "$work/tmp")" ] || fail "SIGINT on the report left $(ls -A "$work/tmp")"
if [ -n "$(find "$work" -name '.abcirl-report-work*' 2>/dev/null)" ]; then
  fail "SIGINT on the report left its work folder"
fi
echo "stress: $trials interruptions and the report's checked ($((SECONDS - start)) s)"

# ---- mixing ------------------------------------------------------------------------------------
# A rerun with another configuration replaces run folders one by one; stopped part-way (a
# signal, a full disk), the folder holds two batches until a rerun completes it. The report must
# refuse it (exit 3), or, while a run holds the folder, stop (exit 2).
changed=$(config stress 1500 ', "snapshot_steps": [5]')
check_report() {  # results root, what happened[, experiment name]
  local folder=$1/${3:-stress}
  run "$report" --results "$1" --out "$work/mixed-report" -q
  if [ "$code" -eq 0 ]; then
    one_batch "$folder" || fail "$2: the report read a folder of two batches and exited 0"
  elif [ "$code" -ne 3 ] && [ "$code" -ne 2 ]; then
    fail "$2: the report exited $code: $(cat "$work/last.log")"
  fi
  if ! one_batch "$folder"; then
    [ "$code" -eq 3 ] || fail "$2: a mixed folder was not refused (exit $code)"
    grep -q "run.json: checksum" "$work/last.log" || fail "$2: $(cat "$work/last.log")"
    mixed=$((mixed + 1))
  fi
}
mixed=0
for trial in 1 2; do
  out="$work/mixed-$trial"
  cp -r "$work/clean" "$out"
  "$abcirl" run "$changed" --out "$out" -q >"$work/trial.log" 2>&1 &
  pid=$!
  # While it runs, reports must never read the folder.
  for _ in 1 2 3; do
    sleep 0.4
    kill -0 "$pid" 2>/dev/null || break
    run "$report" --results "$out" --out "$work/during-report" -q
    if [ "$code" -eq 0 ] && ! one_batch "$out/stress"; then
      fail "a report during a run read two batches and exited 0"
    fi
  done
  kill -s INT "$pid" 2>/dev/null || true
  wait "$pid" || true
  check_report "$out" "a rerun stopped by SIGINT"
done
# A full disk while the tables are assembled, after every run folder was replaced: short runs
# whose largest file is the experiment's sidecar, and a file-size limit below it (4 KiB: each run
# folder's largest file, its obstacles, is about 2.7 kB; experiment.json of 48 runs about 5.4 kB).
wide() {  # extra keys
  local sets
  sets=$(seq -s ', ' 1 24)
  cat >"$work/wide.json" <<EOF
{"name": "wide", "ais": [{"sigma": 0.55, "alpha": 0.72}, {"sigma": 0.62, "alpha": 0.98}],
 "obstacle_sets": [$sets], "max_transitions": 30, "pooled_mle": false,
 "methods": ["grid/exponential"]$1}
EOF
  echo "$work/wide.json"
}
run "$abcirl" run "$(wide "")" --out "$work/full" -q --per-step none
[ "$code" -eq 0 ] || fail "a clean run of short runs exited $code"
code=0
bash -c "ulimit -S -f 4; trap '' XFSZ; exec '$abcirl' run '$(wide ', "snapshot_steps": [5]')' --out '$work/full' -q --per-step none" \
  >"$work/full.log" 2>&1 || code=$?
[ "$code" -eq 2 ] || fail "a rerun on a full disk exited $code: $(cat "$work/full.log")"
grep -q "File too large" "$work/full.log" || fail "a rerun on a full disk: $(cat "$work/full.log")"
one_batch "$work/full/wide" && fail "the full disk struck before any run folder was replaced"
check_report "$work/full" "a rerun on a full disk" wide
[ -z "$(partials "$work/full")" ] || fail "a rerun on a full disk left $(partials "$work/full")"
echo "stress: mixing checked, $mixed folders of two batches refused ($((SECONDS - start)) s)"

if [ "$failures" -gt 0 ]; then
  echo "stress: $failures failures" >&2
  exit 1
fi
echo "stress: every check passed in $((SECONDS - start)) s"
