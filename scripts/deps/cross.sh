#!/usr/bin/env bash
# Set-up hook for the ARM cross builds (toolchains/, presets cross-aarch64 and
# cross-armhf): makes arm64 and armhf foreign architectures so that the target
# libraries in cross.txt (pkg:arm64, pkg:armhf) install beside the host's.
# The package lists are fetched only when an architecture was newly added.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
added=0
for arch in arm64 armhf; do
  if ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
    dpkg --add-architecture "$arch"
    added=1
  fi
done
if [ "$added" = 1 ]; then
  apt-get update -q
fi
