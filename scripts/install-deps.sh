#!/usr/bin/env bash
# Installs every Debian package the project needs: the union of scripts/deps/*.txt,
# after running the set-up hooks scripts/deps/*.sh (e.g. adding a foreign architecture).
# Safe to run repeatedly; needs root (uses sudo when not root).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive

for hook in "$here"/deps/*.sh; do
  [ -e "$hook" ] || continue
  echo "== deps hook $(basename "$hook")"
  $SUDO bash "$hook"
done

mapfile -t pkgs < <(cat "$here"/deps/*.txt | sed -e 's/#.*//' -e 's/[[:space:]]//g' | grep -v '^$' | sort -u)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing ${#missing[@]} packages: ${missing[*]}"
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
