#!/usr/bin/env bash
# Set-up hook for the VM harness (tests/vm): makes arm64 a foreign architecture (for the
# aarch64 libraries the arm64 board guest runs against), then fetches Debian's own
# kernel packages for the x86-64 and arm64 guests and the arm64 busybox into a cache
# that survives fresh clones. tests/vm/st-vm unpacks them into the build tree.
# Also installs the kernel headers matching that kernel, to build vimc out of tree.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
cache=${STEREOTRACK_VM_CACHE:-/var/cache/stereotrack-vm}
mkdir -p "$cache"

if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  dpkg --add-architecture arm64
  apt-get update -q
fi

kernel_pkg() {  # the versioned image package a meta package depends on
  apt-cache depends "$1" 2>/dev/null |
    sed -n 's/^ *Depends: \(linux-image-[0-9][^:]*\).*$/\1/p' | head -n1
}
amd64=$(kernel_pkg linux-image-amd64)
if [ -z "$amd64" ]; then
  apt-get update -q
  amd64=$(kernel_pkg linux-image-amd64)
fi
arm64=$(kernel_pkg linux-image-arm64:arm64)
[ -n "$arm64" ] || arm64=${amd64%-amd64}-arm64
version=${amd64#linux-image-}
echo "VM kernel: $version"

cd "$cache"
fetch() {  # fetch PACKAGE ARCH unless a .deb of it is cached already
  ls "$1"_*_"$2".deb >/dev/null 2>&1 && return 0
  # _apt cannot write here; the download is of signed archive files, so run it as root
  apt-get download -q -o APT::Sandbox::User=root "$1:$2"
}
fetch "$amd64" amd64
fetch "$arm64" arm64
fetch busybox-static arm64
echo "$version" > kernel-version

# kernel headers of exactly this kernel, for vimc (tests/vm/build-vimc.sh)
headers=linux-headers-${version}
dpkg-query -W -f='${Status}' "$headers" 2>/dev/null | grep -q "install ok installed" ||
  apt-get install -y -q --no-install-recommends "$headers"
