#!/usr/bin/env bash
# Checks, without changing anything, that every tracked C++ file is laid out as .clang-format
# says (clang-format --dry-run --Werror): exit 1 listing the files that `clang-format -i` would
# change. CLANG_FORMAT names the program (default clang-format, from the clang package of
# third_party/packages).
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format="${CLANG_FORMAT:-clang-format}"
command -v "$clang_format" >/dev/null ||
  { echo "check-format: $clang_format missing (bash scripts/setup.sh)" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.cpp' '*.h')
unformatted=()
for file in "${files[@]}"; do
  "$clang_format" --dry-run --Werror "$file" >/dev/null 2>&1 || unformatted+=("$file")
done
if [ ${#unformatted[@]} -gt 0 ]; then
  printf 'check-format: not formatted: %s\n' "${unformatted[@]}" >&2
  echo "check-format: ${#unformatted[@]} of ${#files[@]} files; run clang-format -i on them" >&2
  exit 1
fi
echo "check-format: all ${#files[@]} C++ files formatted"
