#!/usr/bin/env bash
# Checks that every `abcirl` command and every --flag that the docs (README.md, docs/*.md,
# experiments/configs/README.md) name exists in the programs' --help output, so the docs
# cannot drift from the command line. Needs the build (scripts/build.sh); BUILD_DIR overrides
# build/. Exit 1 naming each unknown command or flag and the file that names it.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build}"
abcirl="$build/experiments/abcirl"
report="$build/reports/abcirl-report"
for program in "$abcirl" "$report"; do
  [ -x "$program" ] || { echo "check-docs: $program missing: run scripts/build.sh" >&2; exit 2; }
done
docs=(README.md docs/*.md experiments/configs/README.md)

# Flags of other programs that the docs show, with the program they belong to (checked against
# that program's --help when it is installed).
declare -A foreign=(
  [--array]=sbatch [--dependency]=sbatch [--wrap]=sbatch [--parsable]=sbatch [--output]=sbatch
  [--cpus-per-task]=sbatch [--mem]=sbatch [--time]=sbatch
)

# sbatch prints its help only with a configuration to read: a minimal one will do.
help_conf="$(mktemp)"
trap 'rm -f "$help_conf"' EXIT
printf 'ClusterName=help\nSlurmctldHost=localhost\nNodeName=localhost\nPartitionName=p Nodes=localhost\n' \
  >"$help_conf"
foreign_help() { SLURM_CONF="$help_conf" "$1" --help 2>&1; }

# The programs' own words: subcommands and flags from every --help page.
main_help="$("$abcirl" --help)"
mapfile -t commands < <(printf '%s\n' "$main_help" |
  sed -n '/^subcommands:/I,$p' | sed -n 's/^  \([a-z][a-z-]*\) .*/\1/p')
[ ${#commands[@]} -gt 0 ] || { echo "check-docs: no subcommands in abcirl --help" >&2; exit 1; }
help="$main_help"$'\n'"$("$report" --help)"
for command in "${commands[@]}"; do help+=$'\n'"$("$abcirl" "$command" --help)"; done
known_flags="$(printf '%s\n' "$help" | grep -oE -- '--[a-z][a-z0-9_-]*' | sort -u)"

failures=0
checked=0
# Code in the docs: fenced blocks and `inline` spans. Prose mentions ("abcirl is ...") are not
# commands.
code_of() {
  awk '/^ *```/ { fenced = !fenced; next } fenced { print; next } { print "\x01" $0 }' "$1" |
    sed -n 's/^\x01//; t inline; p; b; :inline; s/[^`]*`\([^`]*\)`[^`]*/\1\n/gp'
}
for doc in "${docs[@]}"; do
  # Commands: `abcirl <word>` (also build/experiments/abcirl <word>) in code.
  while read -r command; do
    [ -n "$command" ] || continue
    checked=$((checked + 1))
    if ! grep -qx -- "$command" <<<"$(printf '%s\n' "${commands[@]}")"; then
      echo "check-docs: $doc names 'abcirl $command', which abcirl --help does not list" >&2
      failures=$((failures + 1))
    fi
  done < <(code_of "$doc" | grep -oE '(^|[ /])abcirl [a-z][a-z-]*' | sed 's/.*abcirl //' | sort -u)
  # Flags: every --flag anywhere in the doc.
  while read -r flag; do
    [ -n "$flag" ] || continue
    checked=$((checked + 1))
    # (here-strings, not pipes: grep -q stops early and pipefail would count the writer's SIGPIPE)
    if grep -qx -- "$flag" <<<"$known_flags"; then continue; fi
    if [[ "$flag" == --benchmark_* ]]; then continue; fi  # Google Benchmark's own flags
    if [ -n "${foreign[$flag]:-}" ]; then
      program="${foreign[$flag]}"
      if ! command -v "$program" >/dev/null || grep -q -- "$flag" <<<"$(foreign_help "$program")"; then
        continue
      fi
      echo "check-docs: $doc names $flag of $program, which $program --help does not list" >&2
    else
      echo "check-docs: $doc names $flag, which no abcirl or abcirl-report --help lists" >&2
    fi
    failures=$((failures + 1))
  done < <(grep -ohE -- '(^|[^a-zA-Z0-9_-])--[a-z][a-z0-9_-]*' "$doc" | sed 's/^[^-]*//' | sort -u)
done
if [ "$failures" -gt 0 ]; then
  echo "check-docs: $failures unknown commands or flags" >&2
  exit 1
fi
echo "check-docs: $checked commands and flags named in ${#docs[@]} docs exist"
