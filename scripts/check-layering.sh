#!/usr/bin/env bash
# Checks that the library layering of CONTRIBUTING.md stays one-way, in both places it could
# break: each library's CMakeLists.txt links (target_link_libraries / abcirl_add_library
# PUBLIC and PRIVATE) only abcirl targets below it, and each of its sources and headers
# includes only <abcirl/<library>/...> headers of itself or of a library below it. Exit 1
# naming each offending file and line. Needs nothing but bash, grep and sed.
set -euo pipefail
cd "$(dirname "$0")/.."

# The layering: library, its folder, the libraries it may use directly. Everything a library
# may use is this list's transitive closure. A new library gets a line here.
layers=(
  "core         libs/core"
  "numerics     libs/numerics"
  "world        libs/world        core"
  "controllers  libs/controllers  world numerics"
  "abc          libs/abc          controllers numerics"
  "likelihood   libs/likelihood   controllers numerics"
  "likelihood_scheme libs/likelihood_scheme abc likelihood numerics"
  "switching    libs/switching    abc likelihood numerics"
  "results      libs/results      world"
  "evaluation   libs/evaluation   abc likelihood results numerics"
  "closed_loop  libs/closed_loop  likelihood world"
  "experiments  experiments       evaluation results likelihood likelihood_scheme switching closed_loop"
  "analysis     analysis          results numerics"
  "report       reports           analysis results evaluation controllers"
)
declare -A folder_of direct below
for line in "${layers[@]}"; do
  read -r name folder deps <<<"$line"
  folder_of[$name]="$folder"
  direct[$name]="${deps:-}"
done
closure() {  # every library below $1
  local seen="" queue="${direct[$1]}" next
  while [ -n "${queue// /}" ]; do
    read -r next queue <<<"$queue"
    case " $seen " in *" $next "*) continue ;; esac
    seen="$seen $next"
    queue="$queue ${direct[$next]}"
  done
  echo "$seen"
}
for name in "${!folder_of[@]}"; do below[$name]="$(closure "$name")"; done
# A header folder <abcirl/X/> belongs to library X; the report generator's headers live in
# reports/src and are included by plain name.
allowed() {  # library $1 may use library $2
  [ "$1" = "$2" ] && return 0
  case " ${below[$1]} " in *" $2 "*) return 0 ;; esac
  return 1
}

failures=0
checked=0
for name in "${!folder_of[@]}"; do
  folder="${folder_of[$name]}"
  [ -d "$folder" ] || { echo "check-layering: $folder ($name) missing" >&2; exit 2; }
  # Links: every abcirl::<lib> or abcirl_<lib> named in the folder's CMake files.
  while IFS=: read -r file line text; do
    for target in $(grep -oE 'abcirl(::|_)[a-z_]+' <<<"$text" | sed -E 's/^abcirl(::|_)//'); do
      target="${target%_lib}"  # abcirl_report_lib is the report library
      [ -n "${folder_of[$target]:-}" ] || continue  # abcirl_options, abcirl_test_support...
      checked=$((checked + 1))
      if ! allowed "$name" "$target"; then
        echo "check-layering: $file:$line: $name links $target, which is not below it" >&2
        failures=$((failures + 1))
      fi
    done
  done < <(grep -rnE --include=CMakeLists.txt --include='*.cmake' \
    'abcirl(::|_)[a-z]' "$folder" | grep -vE '^[^:]+:[0-9]+: *#' |
    grep -vE 'add_library\(abcirl_|abcirl_add_library\(|add_executable' || true)
  # Includes: every #include <abcirl/<lib>/...> in the folder's sources and headers.
  while IFS=: read -r file line text; do
    target="$(sed -nE 's|.*#include *<abcirl/([a-z_]+)/.*|\1|p' <<<"$text")"
    checked=$((checked + 1))
    if [ -z "${folder_of[$target]:-}" ]; then
      echo "check-layering: $file:$line: includes abcirl/$target/, which is no library here" >&2
      failures=$((failures + 1))
    elif ! allowed "$name" "$target"; then
      echo "check-layering: $file:$line: $name includes a header of $target, which is not below it" >&2
      failures=$((failures + 1))
    fi
  done < <(grep -rnE --include='*.h' --include='*.cpp' '#include *<abcirl/' "$folder" || true)
done
if [ "$failures" -gt 0 ]; then
  echo "check-layering: $failures links or includes against the layering" >&2
  exit 1
fi
echo "check-layering: $checked links and includes of ${#folder_of[@]} libraries go one way"
