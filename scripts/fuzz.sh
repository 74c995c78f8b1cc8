#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/) with clang, ASan and UBSan into build-fuzz/ and
# runs each for FUZZ_SECONDS (default 60) on a temporary copy of its seed corpus
# (tests/data/fuzz/<reader>/), so the corpus in git is never written to. The fuzzers run at
# the same time, sharing the cores. Fails on any crash, leak, timeout, out-of-memory or sanitizer
# report; the input that caused it is kept in build-fuzz/artifacts/ and its log printed.
# RelWithDebInfo without -DNDEBUG: assertions stay on, so an input that trips one is a crash.
# Extra arguments go to CMake.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-60}"
build="${FUZZ_BUILD_DIR:-build-fuzz}"
fuzzers=(trajectory_reader:trajectory config_reader:config path_name:path_name run_sidecar:run_sidecar)

bash scripts/setup.sh
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DABCIRL_BUILD_FUZZERS=ON -DABCIRL_BUILD_TESTS=OFF \
  "$@" >/dev/null
targets=()
for entry in "${fuzzers[@]}"; do targets+=("fuzz_${entry%%:*}"); done
cmake --build "$build" --parallel "$(nproc)" --target "${targets[@]}"

# The corpus copies, logs and any temporary file go to one scratch folder (in memory when there
# is /dev/shm), removed at the end; crash inputs go to artifacts/. Nothing goes to tests/data/.
scratch_root=/dev/shm
[ -d "$scratch_root" ] && [ -w "$scratch_root" ] || scratch_root="${TMPDIR:-/tmp}"
work="$(mktemp -d "$scratch_root/abcirl-fuzz.XXXXXX")"
trap 'rm -rf "$work"' EXIT
artifacts="$PWD/$build/artifacts"
mkdir -p "$artifacts"

pids=()
for entry in "${fuzzers[@]}"; do
  name="${entry%%:*}"
  corpus="${entry##*:}"
  mkdir -p "$work/$name/corpus" "$work/$name/tmp"
  cp -R "tests/data/fuzz/$corpus/." "$work/$name/corpus/"
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: a blow-up of memory is a bug too.
  # halt_on_error with -fno-sanitize-recover=all (tests/fuzz/CMakeLists.txt): every
  # sanitizer finding is a crash.
  TMPDIR="$work/$name/tmp" \
    ASAN_OPTIONS="detect_leaks=1:halt_on_error=1" UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
    "$build/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=4096 -dict="tests/fuzz/$corpus.dict" -print_final_stats=1 \
    -artifact_prefix="$artifacts/$name-" "$work/$name/corpus" >"$work/$name.log" 2>&1 &
  pids+=("$!")
done

failed=0
for k in "${!fuzzers[@]}"; do
  name="${fuzzers[$k]%%:*}"
  status=0
  wait "${pids[$k]}" || status=$?
  log="$work/$name.log"
  if [ "$status" -ne 0 ] ||
    grep -qE "ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:" "$log"; then
    echo "fuzz: $name FAILED (exit $status); log:" >&2
    tail -n 60 "$log" >&2
    cp "$log" "$artifacts/$name.log"
    failed=1
  else
    runs="$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo '?')"
    echo "fuzz: $name: $runs inputs in ${seconds} s, no crash, leak or sanitizer report"
  fi
done
exit "$failed"
