#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer
# (-DABCIRL_SANITIZE=ON, third_party/cmake/AbcirlOptions.cmake) into build-sanitize/ and runs
# ctest. Any sanitizer report fails, also one from a child process a test starts (the `abcirl`
# executable): reports go to files under build-sanitize/sanitizer-reports/, which must stay
# empty. Extra arguments go to CMake.
#
# Build type: RelWithDebInfo at -O1 without -DNDEBUG. The suite is numerical (Eigen, 140 cells
# x 360 headings x 120 obstacles per step), and unoptimised (Debug) code under ASan runs it
# several times slower than -O1 does; -O1 is also what ASan recommends for accurate reports.
# Dropping NDEBUG keeps assert() and Eigen's index checks on, which a sanitizer build is for.
# -g1 (line tables only) is all a sanitizer report needs for file and line, and compiles about
# a quarter faster than -g.
#
# -Wno-error=maybe-uninitialized: GCC's documentation warns that sanitizers raise false
# positives of -Wmaybe-uninitialized and advises against -Werror with them; GCC 12 reports some
# inside libstdc++ (std::regex) and Eigen's AVX-512 code under ASan. They stay warnings here;
# the Release build keeps them errors.
#
# SANITIZE_EXCLUDE (a ctest -E regex) skips tests; they still run in the Release suite
# (scripts/test.sh). .ci/run uses it for tests that repeat a path already run here many times
# over (statistical coverage loops, end-to-end variants of one report run).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${SANITIZE_BUILD_DIR:-build-sanitize}"
exclude=()
[ -z "${SANITIZE_EXCLUDE:-}" ] || exclude=(-E "$SANITIZE_EXCLUDE")
bash scripts/setup.sh
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_CXX_FLAGS="-Wno-error=maybe-uninitialized" \
  -DABCIRL_SANITIZE=ON -DABCIRL_BUILD_TESTS=ON \
  "$@" >/dev/null

reports="$PWD/$build/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
# halt_on_error and -fno-sanitize-recover=all (AbcirlOptions.cmake): the first report ends the
# process with a failure. log_path: one file per reporting process, checked below.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:strict_string_checks=1:check_initialization_order=1:detect_stack_use_after_return=0:log_path=$reports/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$reports/ubsan"
export LSAN_OPTIONS="log_path=$reports/lsan"

cmake --build "$build" --parallel "$(nproc)"
status=0
(cd "$build" && ctest --output-on-failure --parallel "$(nproc)" --timeout 600 "${exclude[@]}") ||
  status=$?

if compgen -G "$reports/*" >/dev/null; then
  echo "sanitize: sanitizer reports:" >&2
  for report in "$reports"/*; do
    echo "==== $report" >&2
    cat "$report" >&2
  done
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "sanitize: ctest failed" >&2
  exit "$status"
fi
echo "sanitize: every test passed under ASan and UBSan with no report"
