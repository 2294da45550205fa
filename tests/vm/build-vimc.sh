#!/usr/bin/env bash
# Builds vimc (the virtual media-controller camera libcamera supports, not built in
# Debian's kernel) out of tree from Debian's linux-source against the headers of the
# guest's kernel, and installs it into the x86-64 guest's module tree. Cached in the VM
# cache (STEREOTRACK_VM_CACHE); later runs return at once. Exit 77 if the kernel
# package, headers or sources are missing (scripts/install-deps.sh installs them).
set -euo pipefail
cache=${STEREOTRACK_VM_CACHE:-/var/cache/stereotrack-vm}
deb=$(ls "$cache"/linux-image-[0-9]*_amd64.deb 2>/dev/null | sort -V | tail -n1 || true)
[ -n "$deb" ] || { echo "build-vimc: SKIP: no kernel package in $cache"; exit 77; }
kver=$(basename "$deb" | sed -e 's/^linux-image-//' -e 's/_.*$//')
extra=$cache/extra-$kver
headers=/usr/src/linux-headers-$kver
src=$(ls /usr/src/linux-source-*.tar.xz 2>/dev/null | sort -V | tail -n1 || true)

install_into_guest() {  # the unpacked guest trees st-vm has made already
  local g mods
  for g in "$cache"/guest-"$kver"-*/; do
    mods=$g/root/lib/modules/$kver
    [ -d "$mods" ] || continue
    if ! cmp -s "$extra/vimc.ko" "$mods/extra/vimc.ko" 2>/dev/null; then
      mkdir -p "$mods/extra"
      cp "$extra/vimc.ko" "$mods/extra/vimc.ko"
      depmod -b "$g/root" "$kver"
    fi
  done
}

exec 9>"$cache/.lock-vimc"
flock 9
if [ ! -f "$extra/vimc.ko" ]; then
  [ -d "$headers" ] || { echo "build-vimc: SKIP: $headers missing (linux-headers-$kver)"; exit 77; }
  [ -n "$src" ] || { echo "build-vimc: SKIP: no /usr/src/linux-source-*.tar.xz"; exit 77; }
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  echo "build-vimc: building vimc for $kver from $src"
  top=$(basename "$src" .tar.xz)
  tar -xJf "$src" -C "$work" "$top/drivers/media/test-drivers/vimc"
  dir=$work/$top/drivers/media/test-drivers/vimc
  make -s -C "$headers" M="$dir" CONFIG_VIDEO_VIMC=m modules -j"$(nproc)" 2>&1 |
    grep -v 'Skipping BTF generation' || true
  [ -f "$dir/vimc.ko" ] || { echo "build-vimc: the build made no vimc.ko"; exit 1; }
  mkdir -p "$extra"
  cp "$dir/vimc.ko" "$extra/vimc.ko.tmp"
  mv "$extra/vimc.ko.tmp" "$extra/vimc.ko"
fi
install_into_guest
echo "build-vimc: $extra/vimc.ko"
