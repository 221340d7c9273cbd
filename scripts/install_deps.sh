#!/usr/bin/env bash
# Installs the Debian packages haf_grasp needs at build, test and run time, if any is missing
# (idempotent, fast when all are present). Run as root on Debian 12.
# The packages come from scripts/dependencies.tsv, the one table from package.xml's
# dependencies to Debian packages; `make test` checks that table against package.xml and dpkg.
set -euo pipefail
table="$(dirname "$0")/dependencies.tsv"
mapfile -t packages < <(grep -v '^[[:space:]]*\(#\|$\)' "$table" | cut -f2 | tr ' ' '\n' | grep . | sort -u)
if [ ${#packages[@]} -eq 0 ]; then
  echo "install_deps: no packages listed in $table" >&2
  exit 1
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install_deps: missing packages and not root; run: sudo apt-get install ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
