#!/usr/bin/env bash
# Installs the Debian packages of a list (default third_party/packages; for example
# third_party/packages-slurm for scripts/slurm-check.sh), as root or through sudo, skipping apt
# entirely when every one is already installed (or, for the default list, when ABCIRL_SETUP_DONE
# is 1).
set -euo pipefail
cd "$(dirname "$0")/.."
list="${1:-third_party/packages}"
# .ci/run sets the project up once and exports ABCIRL_SETUP_DONE=1 for the scripts it calls next.
if [ "${ABCIRL_SETUP_DONE:-}" = 1 ] && [ "$list" = third_party/packages ]; then
  exit 0
fi
mapfile -t packages < <(grep -v '^\s*#' "$list" | grep -v '^\s*$')
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
